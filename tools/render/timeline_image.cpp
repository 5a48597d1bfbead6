#include "tools/render/timeline_image.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include "tools/render/gps_class_colour.hpp"
#include "tools/render/palette.hpp"

namespace afrlio::tools {
namespace {

using Eigen::Vector2d;

constexpr Rgba kRadarBand = Rgba(palette::kEstimateRadar).with_alpha(50);
constexpr Rgba kDegradedBand = Rgba(palette::kDegradedBand).with_alpha(70);

// One GNSS sample to plot: from gps.csv when the folder has it, else from the timeline's columns.
struct GpsSample {
  double t, lambda, weight;
  GpsClass cls;
};

std::vector<GpsSample> gps_samples(const RunData& run) {
  std::vector<GpsSample> out;
  if (!run.gps.empty()) {
    for (const auto& f : run.gps) out.push_back({f.t, f.lambda, f.weight, f.gps_class});
  } else {
    for (const auto& r : run.timeline)
      if (std::isfinite(r.gps_lambda) || std::isfinite(r.gps_weight))
        out.push_back({r.t, r.gps_lambda, r.gps_weight, r.gps_class});
  }
  return out;
}

// The median step between consecutive items' times t (the upper median), `fallback` for fewer
// than two items.
template <typename Stamped>
double median_step(const std::vector<Stamped>& items, double fallback) {
  std::vector<double> steps;
  for (std::size_t i = 1; i < items.size(); ++i) steps.push_back(items[i].t - items[i - 1].t);
  if (steps.empty()) return fallback;
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  return steps[steps.size() / 2];
}

// Intervals [t_i, t_i+1) of the rows for which `pred` holds, merged; the last row lasts one
// median frame period.
template <typename Pred>
std::vector<std::pair<double, double>> intervals(const std::vector<TimelineRow>& rows, Pred pred) {
  std::vector<std::pair<double, double>> out;
  if (rows.empty()) return out;
  const double period = median_step(rows, 0.1);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!pred(rows[i])) continue;
    const double t0 = rows[i].t, t1 = i + 1 < rows.size() ? rows[i + 1].t : rows[i].t + period;
    if (!out.empty() && std::abs(out.back().second - t0) < 1e-9) {
      out.back().second = t1;
    } else {
      out.emplace_back(t0, t1);
    }
  }
  return out;
}

void bands(Canvas& c, const Scale& time, const Rect& area,
           const std::vector<std::pair<double, double>>& spans, Rgba colour) {
  c.clip(area.x0, area.y0, area.x1, area.y1);
  for (const auto& [t0, t1] : spans) c.fill_rect(time.to_px(t0), area.y0, time.to_px(t1), area.y1, colour);
  c.clear_clip();
}

void strip(Canvas& c, const Scale& time, const Rect& area, const std::string& label,
           const std::vector<std::pair<double, double>>& spans, Rgba on, Rgba off) {
  c.fill_rect(area.x0, area.y0, area.x1, area.y1, off);
  bands(c, time, area, spans, on);
  c.stroke_rect(area.x0, area.y0, area.x1, area.y1, 1.0, palette::kFrame);
  TextStyle t;
  t.size = 16.0;
  t.colour = palette::kText;
  t.h = HAlign::kRight;
  t.v = VAlign::kMiddle;
  c.text(label, area.x0 - 10.0, 0.5 * (area.y0 + area.y1), t);
}

void no_data(Canvas& c, const Rect& a, const std::string& what) {
  TextStyle t;
  t.size = 20.0;
  t.colour = palette::kMutedText;
  t.h = HAlign::kCenter;
  t.v = VAlign::kMiddle;
  c.text(what, 0.5 * (a.x0 + a.x1), 0.5 * (a.y0 + a.y1), t);
}

void panel_title(Canvas& c, const Rect& a, const std::string& title) {
  TextStyle t;
  t.size = 18.0;
  t.weight = FontWeight::kBold;
  t.colour = palette::kText;
  t.v = VAlign::kBottom;
  c.text(title, a.x0, a.y0 - 8.0, t);
}

}  // namespace

TimelineLayout timeline_layout(const RunData& run, ImageSize size) {
  TimelineLayout L;
  const double x0 = 130.0, x1 = size.width - 40.0;
  const double H = size.height;
  const double top = 110.0, bottom = H - 80.0;
  const double usable = bottom - top - 2.0 * 34.0 - 3.0 * 48.0;  // strips and panel titles
  L.mode_strip = {x0, top, x1, top + 26.0};
  L.degraded_strip = {x0, top + 34.0, x1, top + 60.0};
  double y = top + 2.0 * 34.0 + 48.0;
  L.error_panel = {x0, y, x1, y + 0.42 * usable};
  y = L.error_panel.y1 + 48.0;
  L.lambda_panel = {x0, y, x1, y + 0.34 * usable};
  y = L.lambda_panel.y1 + 48.0;
  L.weight_panel = {x0, y, x1, bottom};
  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
  for (const auto& r : run.timeline) t0 = std::min(t0, r.t), t1 = std::max(t1, r.t);
  for (const auto& f : run.gps) t0 = std::min(t0, f.t), t1 = std::max(t1, f.t);
  if (!(t1 > t0)) t0 -= 1.0, t1 += 1.0;
  L.time = Scale{t0, t1, x0, x1, false};
  double emax = 0.0;
  for (const auto& row : run.timeline)
    if (std::isfinite(row.position_error)) emax = std::max(emax, row.position_error);
  L.error = Scale{0.0, std::max(0.1, 1.1 * emax), L.error_panel.y1, L.error_panel.y0, false};
  double lmin = 1.0, lmax = 2.0 * run.summary.t_max;
  for (const auto& g : gps_samples(run))
    if (std::isfinite(g.lambda) && g.lambda > 0.0) lmin = std::min(lmin, g.lambda), lmax = std::max(lmax, g.lambda);
  L.lambda = Scale{std::pow(10.0, std::floor(std::log10(std::max(lmin, 1e-3)))),
                   std::pow(10.0, std::ceil(std::log10(std::min(lmax, 1e9)))), L.lambda_panel.y1,
                   L.lambda_panel.y0, true};
  L.weight = Scale{0.0, 1.05, L.weight_panel.y1, L.weight_panel.y0, false};
  return L;
}

Image draw_timeline_image(Renderer& r, const RunData& run, const RenderOptions& options) {
  const ImageSize size = options.timeline;
  require_size(size, 800, 700, "timeline.png");
  const TimelineLayout L = timeline_layout(run, size);
  Canvas c(r.gl, r.fonts, size.width, size.height, options.supersample, palette::kBackground);
  const RunSummary& s = run.summary;

  TextStyle title;
  title.size = 28.0;
  title.weight = FontWeight::kBold;
  title.colour = palette::kText;
  c.text((s.scenario.empty() ? run.scenario.name : s.scenario) + "  ·  " +
             (s.method.empty() ? std::string("unknown method") : s.method) + "  ·  GPS " +
             (s.gps_policy.empty() ? std::string("unknown") : s.gps_policy) + "  ·  timeline",
         L.mode_strip.x0, 44.0, title);
  TextStyle sub;
  sub.size = 18.0;
  sub.colour = palette::kMutedText;
  c.text("APE " + (s.ape_rmse_m ? format_fixed(*s.ape_rmse_m, 3) + " m" : std::string("n/a")) + "  ·  " +
             std::to_string(run.timeline.size()) + " frames" + (s.failed ? "  ·  FAILED" : ""),
         L.mode_strip.x0, 78.0, sub);

  const auto radar = intervals(run.timeline, [](const TimelineRow& row) { return row.mode == OdometryMode::kRadar; });
  const auto degraded = intervals(run.timeline, [](const TimelineRow& row) { return row.gt_lidar_degraded; });
  strip(c, L.time, L.mode_strip, "mode", radar, palette::kEstimateRadar, palette::kEstimateLidar);
  strip(c, L.time, L.degraded_strip, "degraded", degraded, palette::kDegradedBand, Rgba(238, 238, 238));

  // Position error.
  {
    const Rect& a = L.error_panel;
    const Scale& y = L.error;
    draw_axes(c, a, L.time, y, {"", "position error [m]", false, 17.0});
    bands(c, L.time, a, radar, kRadarBand);
    bands(c, L.time, a, degraded, kDegradedBand);
    panel_title(c, a, "Position error of the estimate");
    c.clip(a.x0, a.y0, a.x1, a.y1);
    std::vector<Vector2d> line;
    const auto flush = [&] {
      if (line.size() == 1) c.disc(line[0], 1.5, palette::kError);
      if (line.size() >= 2) c.stroke(line, 2.0, palette::kError);
      line.clear();
    };
    for (const auto& row : run.timeline) {
      if (!std::isfinite(row.position_error)) {
        flush();
        continue;
      }
      line.emplace_back(L.time.to_px(row.t), y.to_px(row.position_error));
    }
    flush();
    c.clear_clip();
    const std::vector<LegendEntry> legend{
        line_entry("position error", palette::kError, 2.0),
        box_entry("radar mode", kRadarBand, Rgba(palette::kEstimateRadar)),
        box_entry("LiDAR degraded (simulator)", kDegradedBand, Rgba(palette::kDegradedBand)),
    };
    draw_legend_row(c, a.x1, a.y0 - 16.0, legend, 15.0);
  }

  const std::vector<GpsSample> gps = gps_samples(run);
  // Chi-square test statistic, log scale.
  {
    const Rect& a = L.lambda_panel;
    const Scale& y = L.lambda;
    const double lo = y.lo, hi = y.hi;
    draw_axes(c, a, L.time, y, {"", "test statistic λ", false, 17.0});
    bands(c, L.time, a, degraded, kDegradedBand);
    panel_title(c, a, "GNSS chi-square test statistic");
    c.clip(a.x0, a.y0, a.x1, a.y1);
    for (const auto& [t, colour, name] :
         {std::tuple{s.t_min, Rgba(palette::kThresholdMin), "T_min"},
          std::tuple{s.t_max, Rgba(palette::kThresholdMax), "T_max"}}) {
      const double py = y.to_px(t);
      c.stroke({{a.x0, py}, {a.x1, py}}, 2.0, colour, false, Dash{12.0, 7.0});
      TextStyle tl;
      tl.size = 15.0;
      tl.colour = colour;
      tl.v = VAlign::kBottom;
      c.text(std::string(name) + " = " + format_fixed(t, 2), a.x0 + 8.0, py - 3.0, tl);
    }
    std::size_t drawn = 0;
    for (const auto& g : gps) {
      if (!std::isfinite(g.lambda)) continue;
      c.disc({L.time.to_px(g.t), y.to_px(std::clamp(g.lambda, lo, hi))}, 3.0, gps_class_colour(g.cls));
      ++drawn;
    }
    c.clear_clip();
    if (drawn == 0) no_data(c, a, "no GNSS test statistic in this run");
    const std::vector<LegendEntry> legend{
        disc_entry("normal", palette::kGpsNormal, 4.0),
        disc_entry("uncertain", palette::kGpsUncertain, 4.0),
        disc_entry("abnormal", palette::kGpsAbnormal, 4.0),
        disc_entry("not classified", palette::kGpsUnused, 4.0),
    };
    draw_legend_row(c, a.x1, a.y0 - 16.0, legend, 15.0);
  }

  // GNSS weight.
  {
    const Rect& a = L.weight_panel;
    const Scale& y = L.weight;
    draw_axes(c, a, L.time, y, {"time [s]", "GNSS weight", true, 17.0});
    bands(c, L.time, a, degraded, kDegradedBand);
    panel_title(c, a, "GNSS weight in the pose graph");
    c.clip(a.x0, a.y0, a.x1, a.y1);
    // Consecutive fixes joined by a thin line, broken over gaps (a tunnel: no fix).
    const double period = median_step(gps, 1.0);
    std::vector<Vector2d> line, points;
    std::vector<Rgba> colours;
    double last_t = -std::numeric_limits<double>::infinity();
    for (const auto& g : gps) {
      if (!std::isfinite(g.weight)) continue;
      if (g.t - last_t > 3.0 * period) {
        if (line.size() >= 2) c.stroke(line, 1.2, Rgba(160, 160, 160));
        line.clear();
      }
      line.emplace_back(L.time.to_px(g.t), y.to_px(g.weight));
      points.push_back(line.back());
      colours.push_back(gps_class_colour(g.cls));
      last_t = g.t;
    }
    if (line.size() >= 2) c.stroke(line, 1.2, Rgba(160, 160, 160));
    for (std::size_t k = 0; k < points.size(); ++k) c.disc(points[k], 2.6, colours[k]);
    c.clear_clip();
    if (points.empty()) no_data(c, a, "no GNSS weight in this run");
  }
  return c.finish();
}

}  // namespace afrlio::tools
