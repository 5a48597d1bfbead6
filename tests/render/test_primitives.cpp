// The drawing layer: exact colours inside primitives, anti-aliased edges, clipping, real glyphs
// from the font, PNG round trips, box-plot statistics as numpy computes them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "tests/render/pixels.hpp"
#include "tests/render/run_folder.hpp"
#include "tools/render/ape_plot.hpp"
#include "tools/render/box_plot.hpp"
#include "tools/render/canvas.hpp"
#include "tools/render/png_io.hpp"

namespace afrlio::tests {
namespace {

using tools::Rgb;
using tools::Rgba;

TEST(Canvas, PrimitivesHaveExactColoursInsideAndBlendAtEdges) {
  tools::Renderer r;
  tools::Canvas c(r.gl, r.fonts, 200, 100, 2, Rgb{255, 255, 255});
  c.fill_rect(10.0, 10.0, 50.5, 30.0, Rgb{200, 0, 0});  // right edge half a pixel in
  c.disc({100.0, 50.0}, 10.0, Rgb{0, 0, 200});
  c.clip(150.0, 0.0, 200.0, 100.0);
  c.fill_rect(120.0, 60.0, 190.0, 90.0, Rgb{0, 150, 0});  // left part clipped away
  c.clear_clip();
  c.fill_rect(0.0, 95.0, 200.0, 100.0, Rgba(0, 0, 0, 128));  // translucent over white
  const tools::Image img = c.finish();
  ASSERT_EQ(img.width, 200);
  ASSERT_EQ(img.height, 100);
  EXPECT_EQ(img.at(10, 10), (Rgb{200, 0, 0}));   // top-left pixel of the rectangle
  EXPECT_EQ(img.at(49, 29), (Rgb{200, 0, 0}));
  EXPECT_EQ(img.at(9, 10), (Rgb{255, 255, 255}));
  EXPECT_EQ(img.at(50, 20), (Rgb{228, 128, 128}));  // half covered: the average, rounded
  EXPECT_EQ(img.at(100, 50), (Rgb{0, 0, 200}));
  EXPECT_EQ(img.at(100, 41), (Rgb{0, 0, 200}));
  EXPECT_EQ(img.at(100, 38), (Rgb{255, 255, 255}));
  EXPECT_EQ(img.at(140, 75), (Rgb{255, 255, 255}));  // clipped
  EXPECT_EQ(img.at(160, 75), (Rgb{0, 150, 0}));
  const Rgb grey = img.at(5, 97);
  EXPECT_NEAR(grey.r, 127, 1);
  EXPECT_EQ(grey.r, grey.g);
}

TEST(Canvas, TilesJoinSeamlesslyAtEverySupersampling) {
  // 203 x 101 is not a multiple of 2, 3 or 4: the last tiles overhang the image.
  tools::Renderer r;
  for (int ss = 1; ss <= 4; ++ss) {
    tools::Canvas c(r.gl, r.fonts, 203, 101, ss, Rgb{255, 255, 255});
    c.fill_rect(10.0, 10.0, 193.0, 91.0, Rgb{200, 0, 0});
    // A 3D quad over the middle of clip space ([-0.5, 0.5]^2, identity matrices): image pixels
    // x in [50.75, 152.25), y in [25.25, 75.75), wherever the tiles cut it.
    c.begin_3d(Eigen::Matrix4d::Identity(), Eigen::Matrix4d::Identity());
    const std::vector<Eigen::Vector3f> quad{{-0.5f, -0.5f, 0.f}, {0.5f, -0.5f, 0.f}, {0.5f, 0.5f, 0.f},
                                            {-0.5f, -0.5f, 0.f}, {0.5f, 0.5f, 0.f}, {-0.5f, 0.5f, 0.f}};
    c.triangles_3d(quad, std::vector<Rgba>(6, Rgb{0, 160, 0}));
    c.begin_2d();
    const tools::Image img = c.finish();
    ASSERT_EQ(img.width, 203);
    ASSERT_EQ(img.height, 101);
    for (int y = 10; y < 91; ++y)
      for (int x = 10; x < 193; ++x) {
        const bool in_quad = x >= 51 && x < 152 && y >= 26 && y < 75;
        const bool on_edge = !in_quad && x >= 50 && x < 153 && y >= 25 && y < 76;
        if (on_edge) continue;
        ASSERT_EQ(img.at(x, y), in_quad ? (Rgb{0, 160, 0}) : (Rgb{200, 0, 0}))
            << "ss " << ss << " at " << x << ", " << y;
      }
    EXPECT_EQ(img.at(5, 5), (Rgb{255, 255, 255}));
    EXPECT_EQ(img.at(202, 100), (Rgb{255, 255, 255}));
  }
}

TEST(Canvas, TextIsRasterisedFromTheFont) {
  tools::Renderer r;
  tools::Canvas c(r.gl, r.fonts, 400, 100, 2, Rgb{255, 255, 255});
  const tools::TextExtent wide = c.measure("WWWW", 30.0);
  const tools::TextExtent narrow = c.measure("iiii", 30.0);
  EXPECT_GT(wide.width, 2 * narrow.width);  // a proportional font, not boxes
  tools::TextStyle style;
  style.size = 30.0;
  style.colour = Rgb{0, 0, 0};
  c.text("Afrlio 1.0", 20.0, 60.0, style);
  const tools::Image img = c.finish();
  // Ink only between the ascender and descender lines of the text's box.
  const tools::TextExtent e = c.measure("Afrlio 1.0", 30.0);
  const auto ink = [](int, int, Rgb p) { return p.r < 128; };
  const std::size_t inside = count_where(img, 18, 60 - e.ascent, 22 + e.width, 60 + e.descent, ink);
  const std::size_t total = count_where(img, 0, 0, img.width, img.height, ink);
  EXPECT_GT(inside, 300u);
  EXPECT_EQ(inside, total);
  // Anti-aliased: grey levels between ink and paper exist.
  EXPECT_GT(count_where(img, 0, 0, img.width, img.height,
                        [](int, int, Rgb p) { return p.r > 40 && p.r < 215; }), 50u);
}

TEST(Png, RoundTripsEveryPixel) {
  tools::Image img(37, 21);
  for (std::size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = static_cast<std::uint8_t>((i * 7919) % 251);
  TempDir folder("png");
  tools::write_png(folder.path() / "a.png", img);
  const tools::Image back = tools::read_png(folder.path() / "a.png");
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 21);
  EXPECT_EQ(back.rgb, img.rgb);
  EXPECT_EQ(tools::encode_png(img), tools::encode_png(img));
  write_file(folder.path() / "b.png", "not a png");
  EXPECT_THROW(tools::read_png(folder.path() / "b.png"), std::invalid_argument);
}

TEST(BoxPlot, StatisticsMatchNumpy) {
  // numpy: percentile([1..9, 100], [25, 50, 75]) = 3.25, 5.5, 7.75; fences -3.5 and 14.5.
  const tools::BoxStats s = tools::box_stats({5, 3, 1, 2, 4, 100, 6, 7, 8, 9,
                                              std::numeric_limits<double>::quiet_NaN()});
  EXPECT_EQ(s.count, 10u);
  EXPECT_EQ(s.non_finite, 1u);
  EXPECT_DOUBLE_EQ(s.q1, 3.25);
  EXPECT_DOUBLE_EQ(s.median, 5.5);
  EXPECT_DOUBLE_EQ(s.q3, 7.75);
  EXPECT_DOUBLE_EQ(s.whisker_lo, 1.0);
  EXPECT_DOUBLE_EQ(s.whisker_hi, 9.0);
  ASSERT_EQ(s.outliers.size(), 1u);
  EXPECT_DOUBLE_EQ(s.outliers[0], 100.0);
  EXPECT_DOUBLE_EQ(s.mean, 14.5);
  EXPECT_EQ(tools::box_stats({}).count, 0u);
}

TEST(BoxPlot, DrawsOneBoxPerGroupDeterministically) {
  TempDir folder("box");
  const tools::BoxGroups groups{{"afrlio", {0.40, 0.42, 0.45, 0.39, 0.41}},
                                {"lio", {1.2, 1.9, 2.4, 1.5, std::numeric_limits<double>::infinity()}},
                                {"rio", {}}};
  tools::render_box_plot(folder.path() / "a.png", "APE per method", groups);
  tools::render_box_plot(folder.path() / "b.png", "APE per method", groups);
  const tools::Image a = tools::read_png(folder.path() / "a.png");
  EXPECT_EQ(a.width, 1600);
  EXPECT_EQ(a.height, 1000);
  EXPECT_EQ(tools::encode_png(a), tools::encode_png(tools::read_png(folder.path() / "b.png")));
  // The first group's colour (Tableau blue) appears in the left third, the second's (orange) in
  // the middle third, nothing of either in the right third (an empty group).
  const auto has = [&](int x0, int x1, Rgb colour) {
    return count_where(a, x0, 0, x1, a.height, [&](int, int, Rgb p) { return p == colour; }) > 20;
  };
  const Rgb blue{31, 119, 180}, orange{255, 127, 14};
  EXPECT_TRUE(has(110, 590, blue));
  EXPECT_FALSE(has(590, 1070, blue));
  EXPECT_TRUE(has(590, 1070, orange));
  EXPECT_FALSE(has(1070, 1560, orange));
  EXPECT_THROW(tools::render_box_plot(folder.path() / "c.png", "none", {}), std::invalid_argument);
}

TEST(BoxPlot, ApeBoxesSpanTheQuartilesOnTheAxis) {
  // The public entry point of compare / montecarlo: each box's outline (the group's colour) has
  // its horizontal edges on the rows of the first and third quartiles of the value axis.
  TempDir folder("ape");
  const std::vector<std::pair<std::string, std::vector<double>>> groups{
      {"afrlio", {0.40, 0.42, 0.45, 0.39, 0.41, 0.60}},
      {"lio", {1.2, 1.9, 2.4, 1.5, 3.1, std::numeric_limits<double>::quiet_NaN()}}};
  const std::filesystem::path png = folder.path() / "ape.png";
  tools::render_ape_boxplot(groups, "APE per method", png);
  const tools::Image img = tools::read_png(png);
  ASSERT_EQ(img.width, 1600);
  ASSERT_EQ(img.height, 1000);
  const tools::BoxPlotLayout L = tools::box_plot_layout(groups, {1600, 1000});
  ASSERT_EQ(L.centre_x.size(), 2u);
  const Rgb colours[] = {{31, 119, 180}, {255, 127, 14}};
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const tools::BoxStats s = tools::box_stats(groups[k].second);
    // Every pixel of the colour in the group's column, and the rows it spans.
    const int x0 = static_cast<int>(L.centre_x[k] - L.half_width - 3.0);
    const int x1 = static_cast<int>(L.centre_x[k] + L.half_width + 3.0);
    int top = img.height, bottom = -1;
    count_where(img, x0, static_cast<int>(L.area.y0), x1, static_cast<int>(L.area.y1),
                [&](int x, int y, Rgb p) {
                  // The box's vertical edges (not the value dots, which blend with the fill).
                  if (p != colours[k] || std::abs(x + 0.5 - (L.centre_x[k] - L.half_width)) > 1.5)
                    return false;
                  top = std::min(top, y);
                  bottom = std::max(bottom, y);
                  return true;
                });
    EXPECT_NEAR(top + 0.5, L.y.to_px(s.q3), 1.6) << groups[k].first;
    EXPECT_NEAR(bottom + 0.5, L.y.to_px(s.q1), 1.6) << groups[k].first;
  }
  // Both groups' medians are where box_stats puts them: lio's far above afrlio's.
  EXPECT_LT(L.y.to_px(tools::box_stats(groups[1].second).median),
            L.y.to_px(tools::box_stats(groups[0].second).median) - 200.0);
  EXPECT_THROW(tools::render_ape_boxplot({}, "none", folder.path() / "none.png"), std::invalid_argument);
}

}  // namespace
}  // namespace afrlio::tests
