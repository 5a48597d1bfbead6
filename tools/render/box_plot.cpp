#include "tools/render/box_plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tools/render/canvas.hpp"
#include "tools/render/palette.hpp"
#include "tools/render/plot.hpp"
#include "tools/render/png_io.hpp"

namespace afrlio::tools {
namespace {

using Eigen::Vector2d;

// A qualitative palette (Tableau 10), one colour per group in order.
constexpr Rgb kGroupColours[] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},  {214, 39, 40},
                                 {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127},
                                 {188, 189, 34},  {23, 190, 207}};

// numpy.percentile's default ("linear"): h = (n - 1) p between the two nearest order statistics.
double percentile(const std::vector<double>& sorted, double p) {
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

BoxStats box_stats(const std::vector<double>& values) {
  BoxStats s;
  std::vector<double> v;
  for (const double x : values) {
    if (std::isfinite(x)) v.push_back(x);
    else ++s.non_finite;
  }
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  s.q1 = percentile(v, 0.25);
  s.median = percentile(v, 0.5);
  s.q3 = percentile(v, 0.75);
  double sum = 0.0;
  for (const double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  const double iqr = s.q3 - s.q1;
  const double fence_lo = s.q1 - 1.5 * iqr, fence_hi = s.q3 + 1.5 * iqr;
  s.whisker_lo = s.q1;
  s.whisker_hi = s.q3;
  for (const double x : v) {
    if (x < fence_lo || x > fence_hi) {
      s.outliers.push_back(x);
    } else {
      s.whisker_lo = std::min(s.whisker_lo, x);
      s.whisker_hi = std::max(s.whisker_hi, x);
    }
  }
  return s;
}

BoxPlotLayout box_plot_layout(const BoxGroups& groups, ImageSize size) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& g : groups)
    for (const double v : g.second)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(hi >= lo)) lo = 0.0, hi = 1.0;
  // Figures like the APE are non-negative: start the axis at 0 then.
  const double ylo = lo >= 0.0 ? 0.0 : lo - 0.05 * (hi - lo);
  double yhi = hi + 0.08 * std::max(hi - ylo, 1e-9);
  if (!(yhi > ylo)) yhi = ylo + 1.0;
  BoxPlotLayout L;
  L.area = Rect{110.0, 90.0, size.width - 40.0, size.height - 110.0};
  L.y = Scale{ylo, yhi, L.area.y1, L.area.y0, false};
  const double n = static_cast<double>(std::max<std::size_t>(groups.size(), 1));
  const Scale x{0.0, n, L.area.x0, L.area.x1, false};
  for (std::size_t k = 0; k < groups.size(); ++k)
    L.centre_x.push_back(x.to_px(static_cast<double>(k) + 0.5));
  L.half_width = 0.5 * std::min(140.0, 0.55 * L.area.width() / n);
  return L;
}

Image draw_box_plot(Renderer& r, const std::string& title, const BoxGroups& groups,
                    const BoxPlotOptions& options) {
  if (groups.empty()) throw std::invalid_argument("a box plot needs at least one group");
  const ImageSize size = options.size;
  require_size(size, 400, 300, "a box plot");
  std::vector<BoxStats> stats;
  for (const auto& g : groups) stats.push_back(box_stats(g.second));
  const BoxPlotLayout L = box_plot_layout(groups, size);
  const Rect& area = L.area;
  const Scale& y = L.y;
  const double half = L.half_width;

  Canvas c(r.gl, r.fonts, size.width, size.height, options.supersample, palette::kBackground);
  TextStyle t;
  t.size = 28.0;
  t.weight = FontWeight::kBold;
  t.colour = palette::kText;
  c.text(title, 110.0, 50.0, t);
  // Category axis: no numeric x ticks.
  draw_axes(c, area, Scale{0.0, 0.0, area.x0, area.x1, false}, y, {"", options.y_label, false, 17.0});

  c.clip(area.x0, area.y0, area.x1, area.y1);
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const BoxStats& s = stats[k];
    const double cx = L.centre_x[k];
    const Rgb col = kGroupColours[k % std::size(kGroupColours)];
    if (s.count == 0) {
      TextStyle none;
      none.size = 17.0;
      none.colour = palette::kMutedText;
      none.h = HAlign::kCenter;
      none.v = VAlign::kMiddle;
      c.text("no finite value", cx, 0.5 * (area.y0 + area.y1), none);
      continue;
    }
    const double yq1 = y.to_px(s.q1), yq3 = y.to_px(s.q3), ymed = y.to_px(s.median);
    c.stroke({{cx, y.to_px(s.whisker_lo)}, {cx, yq1}}, 2.0, palette::kFrame);
    c.stroke({{cx, yq3}, {cx, y.to_px(s.whisker_hi)}}, 2.0, palette::kFrame);
    for (const double w : {s.whisker_lo, s.whisker_hi})
      c.stroke({{cx - 0.5 * half, y.to_px(w)}, {cx + 0.5 * half, y.to_px(w)}}, 2.0, palette::kFrame);
    c.fill_rect(cx - half, yq3, cx + half, yq1, Rgba(col).with_alpha(90));
    c.stroke_rect(cx - half, yq3, cx + half, yq1, 2.0, col);
    c.stroke({{cx - half, ymed}, {cx + half, ymed}}, 3.0, palette::kText);
    // Every value as a dot, spread over the box by a fixed low-discrepancy sequence.
    std::size_t i = 0;
    for (const double v : groups[k].second) {
      if (!std::isfinite(v)) continue;
      const double jitter = std::fmod(0.5 + 0.6180339887498949 * static_cast<double>(i++), 1.0) - 0.5;
      c.disc({cx + 1.2 * half * jitter, y.to_px(v)}, 3.0, Rgba(col).with_alpha(200));
    }
    for (const double o : s.outliers) c.ring({cx, y.to_px(o)}, 5.5, 1.8, palette::kText);
    const Vector2d m(cx, y.to_px(s.mean));
    c.fill_polygon({m + Vector2d(0, -7), m + Vector2d(7, 0), m + Vector2d(0, 7), m + Vector2d(-7, 0)},
                   Rgba(255, 255, 255));
    c.stroke({m + Vector2d(0, -7), m + Vector2d(7, 0), m + Vector2d(0, 7), m + Vector2d(-7, 0)}, 1.8,
             palette::kText, true);
    TextStyle v;
    v.size = 15.0;
    v.colour = palette::kText;
    v.v = VAlign::kMiddle;
    c.text(format_fixed(s.median, 3), cx + half + 6.0, ymed, v);
  }
  c.clear_clip();
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const double cx = L.centre_x[k];
    const TextStyle name{.size = 18.0, .colour = palette::kText, .weight = FontWeight::kBold, .h = HAlign::kCenter,
                         .v = VAlign::kTop};
    c.text(groups[k].first, cx, area.y1 + 12.0, name);
    TextStyle n = name;
    n.size = 15.0;
    n.weight = FontWeight::kRegular;
    n.colour = palette::kMutedText;
    std::string count = "n = " + std::to_string(stats[k].count);
    if (stats[k].non_finite > 0) count += ", " + std::to_string(stats[k].non_finite) + " failed";
    c.text(count, cx, area.y1 + 40.0, n);
  }
  TextStyle note;
  note.size = 14.0;
  note.colour = palette::kMutedText;
  note.h = HAlign::kRight;
  note.v = VAlign::kBottom;
  c.text("box: quartiles, bar: median, diamond: mean, whiskers: 1.5 IQR, rings: outliers",
         area.x1, area.y0 - 8.0, note);
  return c.finish();
}

void render_box_plot(const std::filesystem::path& path, const std::string& title,
                     const BoxGroups& groups, const BoxPlotOptions& options) {
  Renderer r;
  write_png(path, draw_box_plot(r, title, groups, options));
}

}  // namespace afrlio::tools
