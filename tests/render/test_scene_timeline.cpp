// scene.png and timeline.png: labelled points appear in their colours where the camera projects
// them; the world's geometry stands in for a missing point cloud; the timeline's strips, bands,
// error curve and thresholds lie where its scales put them.
#include <gtest/gtest.h>

#include "tests/render/pixels.hpp"
#include "tests/render/run_folder.hpp"
#include "tools/render/palette.hpp"
#include "tools/render/png_io.hpp"
#include "tools/render/render_run.hpp"
#include "tools/render/scene_image.hpp"
#include "tools/render/timeline_image.hpp"

namespace afrlio::tests {
namespace {

namespace pal = tools::palette;
using Eigen::Vector2d;

tools::RenderOptions only_scene() {
  tools::RenderOptions o;
  o.draw_trajectory = o.draw_timeline = false;
  return o;
}

TEST(SceneImage, LabelledPointsAppearWhereTheyProject) {
  TempDir folder("scene");
  const SyntheticTruth truth = write_run_folder(folder.path());
  const auto o = only_scene();
  const auto written = tools::render_run(folder.path(), o);
  ASSERT_EQ(written.size(), 1u);
  const tools::Image img = tools::read_png(folder.path() / "scene.png");
  EXPECT_EQ(img.width, 1800);
  EXPECT_EQ(img.height, 1350);
  const tools::RunData run = tools::load_run(folder.path());
  const tools::SceneCamera cam = tools::scene_camera(run, o.scene);
  // The whole ground truth is in view.
  for (const auto& p : truth.groundtruth) {
    const auto px = cam.project(p.p_world_body);
    ASSERT_TRUE(px.has_value());
    EXPECT_TRUE(px->x() > 0 && px->x() < img.width && px->y() > 0 && px->y() < img.height);
  }
  const auto dyn = cam.project(truth.dynamic_cluster);
  const auto radar = cam.project(truth.radar_cluster);
  ASSERT_TRUE(dyn && radar);
  EXPECT_TRUE(colour_near(img, *dyn, 12.0, pal::kLidarDynamic));
  EXPECT_TRUE(colour_near(img, *radar, 12.0, pal::kRadar));
  // Nothing dynamic-coloured far from the person (legend swatches excluded: top-left corner).
  const std::size_t stray = count_where(img, 0, 0, img.width, img.height, [&](int x, int y, tools::Rgb c) {
    return c == pal::kLidarDynamic && x > 520 && (Vector2d(x, y) - *dyn).norm() > 60.0;
  });
  EXPECT_EQ(stray, 0u);
  // The trajectory is drawn over the map.
  EXPECT_TRUE(colour_near(img, *cam.project(truth.groundtruth[500].p_world_body), 4.0, pal::kGroundTruth));
}

TEST(SceneImage, WithoutPointsTheWorldGeometryIsDrawn) {
  TempDir folder("scene-world");
  SyntheticRun cfg;
  cfg.scene_points = false;
  write_run_folder(folder.path(), cfg);
  const auto o = only_scene();
  tools::render_run(folder.path(), o);
  const tools::Image img = tools::read_png(folder.path() / "scene.png");
  const tools::SceneCamera cam = tools::scene_camera(tools::load_run(folder.path()), o.scene);
  // The top face of the box at (0, -22), 10 m tall, 12 x 10 m: a shade of the building grey, in
  // front of the path (so nothing else covers it).
  const auto top = cam.project({0.0, -22.0, 10.0});
  ASSERT_TRUE(top.has_value());
  const tools::Rgb c = img.at(static_cast<int>(top->x()), static_cast<int>(top->y()));
  const double k = c.r / static_cast<double>(pal::kBuilding.r);
  EXPECT_GT(k, 0.45);
  EXPECT_LE(k, 1.0);
  EXPECT_NEAR(c.g, pal::kBuilding.g * k, 2.0);
  EXPECT_NEAR(c.b, pal::kBuilding.b * k, 2.0);
}

TEST(TimelineImage, StripsBandsCurveAndThresholdsLieOnTheirScales) {
  TempDir folder("timeline");
  const SyntheticTruth truth = write_run_folder(folder.path());
  tools::RenderOptions o;
  o.draw_trajectory = o.draw_scene = false;
  tools::render_run(folder.path(), o);
  const tools::Image img = tools::read_png(folder.path() / "timeline.png");
  EXPECT_EQ(img.width, 1800);
  EXPECT_EQ(img.height, 1350);
  const tools::RunData run = tools::load_run(folder.path());
  const tools::TimelineLayout L = tools::timeline_layout(run, o.timeline);
  const auto mid_y = [](const tools::Rect& r) { return static_cast<int>(0.5 * (r.y0 + r.y1)); };
  const auto px = [&](double t) { return static_cast<int>(L.time.to_px(t)); };
  // Mode strip: radar from frame 400 to 600 (t 40 to 60 s), LiDAR elsewhere.
  EXPECT_EQ(img.at(px(20.0), mid_y(L.mode_strip)), pal::kEstimateLidar);
  EXPECT_EQ(img.at(px(50.0), mid_y(L.mode_strip)), pal::kEstimateRadar);
  EXPECT_EQ(img.at(px(80.0), mid_y(L.mode_strip)), pal::kEstimateLidar);
  // Degraded strip: frames 380 to 580.
  EXPECT_EQ(img.at(px(48.0), mid_y(L.degraded_strip)), pal::kDegradedBand);
  EXPECT_NE(img.at(px(30.0), mid_y(L.degraded_strip)), pal::kDegradedBand);
  EXPECT_NE(img.at(px(59.0), mid_y(L.degraded_strip)), pal::kDegradedBand);
  // The error curve (0.3 m, then growing) passes where the error scale puts it.
  for (const int k : {100, 300, 800}) {
    const auto& row = run.timeline[static_cast<std::size_t>(k)];
    EXPECT_TRUE(colour_near(img, {L.time.to_px(row.t), L.error.to_px(row.position_error)}, 2.5, pal::kError)) << k;
  }
  // The radar band shades the error panel between 40 and 60 s and not before.
  const tools::Rgb in_band = img.at(px(45.0), static_cast<int>(L.error_panel.y0 + 120));
  const tools::Rgb out_band = img.at(px(25.0), static_cast<int>(L.error_panel.y0 + 120));
  EXPECT_NE(in_band, out_band);
  EXPECT_GT(in_band.r, in_band.b);  // orange tint
  // T_max = 22.46 and T_min = 12.59 lines, dashed, across the statistic panel.
  for (const auto& [value, colour] : {std::pair{22.46, pal::kThresholdMax}, std::pair{12.59, pal::kThresholdMin}}) {
    const int y = static_cast<int>(L.lambda.to_px(value));
    const std::size_t n = count_where(img, static_cast<int>(L.lambda_panel.x0), y - 1,
                                      static_cast<int>(L.lambda_panel.x1), y + 2,
                                      [&](int, int, tools::Rgb c) { return c == colour; });
    EXPECT_GT(n, 1000u) << value;
  }
}

}  // namespace
}  // namespace afrlio::tests
