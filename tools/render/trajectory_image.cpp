#include "tools/render/trajectory_image.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "tools/render/map_details.hpp"
#include "tools/render/map_world.hpp"
#include "tools/render/gps_class_colour.hpp"
#include "tools/render/palette.hpp"

namespace afrlio::tools {
namespace {

using Eigen::Vector2d;

constexpr double kTitleHeight = 100.0, kLegendWidth = 390.0;
constexpr double kGroundTruthWidth = 8.0, kEstimateWidth = 3.5, kOdometryWidth = 1.8;

Vector2d xy(const StampedPose& p) { return p.p_world_body.head<2>(); }

Rgba mode_colour(OdometryMode m) {
  return m == OdometryMode::kRadar ? Rgba(palette::kEstimateRadar) : Rgba(palette::kEstimateLidar);
}

// Draws `points` clipped to `box`, at `width` pixels.
void stroke_clipped(Canvas& c, const MapView& v, const std::vector<Vector2d>& points,
                    const Eigen::AlignedBox2d& box, double width, Rgba colour, Dash dash = {}) {
  for (const auto& piece : clip_polyline(points, box)) c.stroke(to_pixels(v, piece), width, colour, false, dash);
}

void draw_map_ticks(Canvas& c, const MapView& v) {
  const Rect& p = v.panel;
  const int target = std::max(3, static_cast<int>(p.width() / 150.0));
  const double step = nice_step(v.world.min().x(), v.world.max().x(), target);
  TextStyle t;
  t.size = 16.0;
  t.colour = palette::kText;
  t.h = HAlign::kCenter;
  t.v = VAlign::kTop;
  for (const double x : nice_ticks(v.world.min().x(), v.world.max().x(), target)) {
    const double px = v.to_pixel({x, 0.0}).x();
    c.fill_rect(px - 0.75, p.y1, px + 0.75, p.y1 + 6.0, palette::kFrame);
    c.text(format_number(x, step), px, p.y1 + 8.0, t);
  }
  t.h = HAlign::kRight;
  t.v = VAlign::kMiddle;
  for (const double y : nice_ticks(v.world.min().y(), v.world.max().y(), target)) {
    const double py = v.to_pixel({0.0, y}).y();
    c.fill_rect(p.x0 - 6.0, py - 0.75, p.x0, py + 0.75, palette::kFrame);
    c.text(format_number(y, step), p.x0 - 9.0, py, t);
  }
  t.h = HAlign::kCenter;
  t.v = VAlign::kTop;
  c.text("x [m]", 0.5 * (p.x0 + p.x1), p.y1 + 32.0, t);
  t.vertical = true;
  t.v = VAlign::kBottom;
  c.text("y [m]", p.x0 - 58.0, 0.5 * (p.y0 + p.y1), t);
}

void draw_grid(Canvas& c, const MapView& v, const Eigen::AlignedBox2d& ground) {
  const int target = std::max(3, static_cast<int>(v.panel.width() / 150.0));
  const Vector2d g0 = v.to_pixel(ground.min()), g1 = v.to_pixel(ground.max());
  for (const double x : nice_ticks(v.world.min().x(), v.world.max().x(), target)) {
    if (x < ground.min().x() || x > ground.max().x()) continue;
    const double px = v.to_pixel({x, 0.0}).x();
    c.fill_rect(px - 0.5, g1.y(), px + 0.5, g0.y(), palette::kGrid);
  }
  for (const double y : nice_ticks(v.world.min().y(), v.world.max().y(), target)) {
    if (y < ground.min().y() || y > ground.max().y()) continue;
    const double py = v.to_pixel({0.0, y}).y();
    c.fill_rect(g0.x(), py - 0.5, g1.x(), py + 0.5, palette::kGrid);
  }
}

// In the bottom-left corner of the panel, or the bottom-right one if fewer of `path`'s points
// (pixels) fall under it or within 30 px of it there (the start and end labels).
void draw_scale_bar(Canvas& c, const MapView& v, const std::vector<Vector2d>& path) {
  const double target_m = v.world.sizes().x() / 6.0;
  // The longest 1, 2 or 5 times a power of ten within a sixth of the view.
  const double base = std::pow(10.0, std::floor(std::log10(target_m)));
  double len = base;
  for (const double f : {2.0, 5.0})
    if (base * f <= target_m) len = base * f;
  const double px = len * v.px_per_m;
  const double y0 = v.panel.y1 - 30.0;
  const auto covered = [&](double x0) {
    const Rect box{x0 - 42.0, y0 - 64.0, x0 + px + 74.0, y0 + 48.0};
    return std::count_if(path.begin(), path.end(), [&](const Vector2d& q) { return box.contains(q.x(), q.y()); });
  };
  const double left = v.panel.x0 + 24.0, right = v.panel.x1 - px - 56.0;
  const double x0 = right > left && covered(right) < covered(left) ? right : left;
  c.fill_rect(x0 - 12.0, y0 - 34.0, x0 + px + 44.0, y0 + 18.0, Rgba(255, 255, 255, 215));
  for (int k = 0; k < 4; ++k)
    c.fill_rect(x0 + k * px / 4.0, y0, x0 + (k + 1) * px / 4.0, y0 + 8.0,
                k % 2 == 0 ? Rgba(palette::kText) : Rgba(255, 255, 255));
  c.stroke_rect(x0, y0, x0 + px, y0 + 8.0, 1.2, palette::kText);
  TextStyle t;
  t.size = 15.0;
  t.colour = palette::kText;
  t.h = HAlign::kCenter;
  t.v = VAlign::kBottom;
  c.text("0", x0, y0 - 4.0, t);
  c.text(format_number(len, len) + " m", x0 + px, y0 - 4.0, t);
}

std::string title_of(const RunData& run) {
  const RunSummary& s = run.summary;
  std::string title = s.scenario.empty() ? run.scenario.name : s.scenario;
  title += "  ·  " + (s.method.empty() ? std::string("unknown method") : s.method);
  title += "  ·  GPS " + (s.gps_policy.empty() ? std::string("unknown") : s.gps_policy);
  title += "  ·  APE " + (s.ape_rmse_m ? format_fixed(*s.ape_rmse_m, 3) + " m" : std::string("n/a"));
  return title;
}

std::string subtitle_of(const RunData& run) {
  const RunSummary& s = run.summary;
  std::string sub;
  const auto add = [&](const std::string& part) { sub += (sub.empty() ? "" : "  ·  ") + part; };
  if (s.seed) add("seed " + std::to_string(*s.seed));
  add(std::to_string(run.estimate.size()) + " frames");
  double length = 0.0;
  for (std::size_t i = 1; i < run.groundtruth.size(); ++i)
    length += (run.groundtruth[i].p_world_body - run.groundtruth[i - 1].p_world_body).norm();
  add(format_fixed(s.distance_m.value_or(length), 1) + " m");
  if (run.groundtruth.size() >= 2)
    add(format_fixed(s.duration_s.value_or(run.groundtruth.back().t - run.groundtruth.front().t), 1) + " s");
  add(run.estimate_aligned ? "estimate SE(3)-aligned to the ground truth, as for the APE"
                           : "estimate as written (no SE(3) alignment possible)");
  return sub;
}

void draw_side_panel(Canvas& c, const TrajectoryLayout& L, const RunData& run) {
  const double fs = 17.0;
  double y = L.legend.y0;
  const std::vector<LegendEntry> trajectory{
      line_entry("ground truth", palette::kGroundTruth, 7.0),
      line_entry("estimate, LiDAR mode", palette::kEstimateLidar, 3.5),
      line_entry("estimate, radar mode", palette::kEstimateRadar, 3.5),
      line_entry("front-end odometry", palette::kOdometry, kOdometryWidth),
  };
  y = draw_legend(c, L.legend.x0, y, trajectory, fs, "Trajectories").y1 + 14.0;
  std::vector<LegendEntry> gps{
      disc_entry("normal", palette::kGpsNormal, 5.0),
      disc_entry("uncertain", palette::kGpsUncertain, 5.0),
      disc_entry("abnormal", palette::kGpsAbnormal, 5.0),
      disc_entry("not classified", palette::kGpsUnused, 4.0),
      {"rejected", [](Canvas& cv, const Vector2d& p) {
         cv.disc(p, 5.0, palette::kGpsAbnormal);
         cv.cross(p, 5.0, 2.0, palette::kGpsRejectedMark);
       }},
  };
  y = draw_legend(c, L.legend.x0, y, gps, fs, "GNSS fixes").y1 + 14.0;
  const std::vector<LegendEntry> world{
      box_entry("building", palette::kBuilding, palette::kBuildingEdge),
      disc_entry("pole", palette::kPole, 5.0),
      box_entry("tunnel (walls, roof)", Rgba(palette::kTunnelRoof).with_alpha(110), palette::kTunnelWall),
      box_entry("smoke (by optical depth)", Rgba(palette::kSmoke).with_alpha(150), Rgba(palette::kSmoke)),
      line_entry("actor path", palette::kActorPath, 2.2, Dash{8.0, 5.0}),
  };
  y = draw_legend(c, L.legend.x0, y, world, fs, "World").y1 + 24.0;

  // Figures of the run, counted from its files.
  std::size_t radar_frames = 0, switches = 0;
  for (std::size_t i = 0; i < run.estimate_modes.size(); ++i) {
    radar_frames += run.estimate_modes[i] == OdometryMode::kRadar ? 1 : 0;
    if (i > 0 && run.estimate_modes[i] != run.estimate_modes[i - 1]) ++switches;
  }
  std::size_t rejected = 0, outliers = 0;
  for (const auto& f : run.gps) {
    rejected += f.rejected() ? 1 : 0;
    outliers += f.outlier_gt ? 1 : 0;
  }
  TextStyle t;
  t.size = fs;
  t.colour = palette::kText;
  t.v = VAlign::kTop;
  const auto line = [&](const std::string& s) {
    c.text(s, L.legend.x0 + 4.0, y, t);
    y += 1.55 * fs;
  };
  const RunSummary& s = run.summary;
  line("APE RMSE: " + (s.ape_rmse_m ? format_fixed(*s.ape_rmse_m, 3) + " m" : std::string("n/a")));
  const auto drawn = [](bool aligned) { return aligned ? "SE(3)-aligned (APE)" : "as written"; };
  line(std::string("estimate drawn ") + drawn(run.estimate_aligned));
  if (!run.odometry.empty()) line(std::string("odometry drawn ") + drawn(run.odometry_aligned));
  const double share = run.estimate.empty() ? 0.0 : 100.0 * radar_frames / run.estimate.size();
  line("radar mode: " + format_fixed(share, 1) + " % of frames, " + std::to_string(switches) + " switches");
  line("GNSS: " + std::to_string(run.gps.size()) + " fixes, " + std::to_string(rejected) + " rejected");
  line("GNSS outliers (simulator): " + std::to_string(outliers));
  if (s.failed) {
    t.colour = palette::kGpsAbnormal;
    t.weight = FontWeight::kBold;
    line("estimator FAILED (diverged)");
  }
}

// The details' outlines on the overview, each with its letter (under the fixes and trajectories).
void draw_detail_marks(Canvas& c, const MapView& overview, const std::vector<MapDetail>& details) {
  const TextStyle t{.size = 17.0, .colour = palette::kText, .weight = FontWeight::kBold, .h = HAlign::kLeft,
                    .v = VAlign::kBottom};
  for (const MapDetail& d : details) {
    const Vector2d a = overview.to_pixel(d.view.world.min()), b = overview.to_pixel(d.view.world.max());
    c.stroke_rect(a.x(), b.y(), b.x(), a.y(), 2.0, palette::kText);
    // Above the outline's corner, or inside it where that would leave the panel.
    const double above = b.y() - 4.0;
    const double x = std::max(a.x(), overview.panel.x0) + 2.0;
    c.text(std::string(1, d.letter), x, above - 18.0 > overview.panel.y0 ? above : std::max(b.y(), overview.panel.y0) + 22.0, t);
  }
}

// One map panel: off-world background, the ground, then the world, the outlines of `details`
// (on the overview), the fixes and the trajectories, clipped to the panel; its frame, ticks and
// scale bar.
void draw_map(Canvas& c, const MapView& v, const RunData& run, const Eigen::AlignedBox2d& ground,
              const std::vector<MapDetail>& details = {}) {
  const Rect& p = v.panel;
  c.clip(p.x0, p.y0, p.x1, p.y1);
  c.fill_rect(p.x0, p.y0, p.x1, p.y1, palette::kOffWorld);
  const Vector2d g0 = v.to_pixel(ground.min()), g1 = v.to_pixel(ground.max());
  c.fill_rect(g0.x(), g1.y(), g1.x(), g0.y(), palette::kGround);
  draw_grid(c, v, ground);
  draw_world_from_above(c, v, run.scenario.world);
  draw_detail_marks(c, v, details);

  // GNSS fixes under the trajectories (they scatter around the path); crosses on rejected ones.
  for (const auto& f : run.gps)
    c.disc(v.to_pixel(f.p_world.head<2>()), f.gps_class == GpsClass::kNone ? 3.0 : 4.2,
           gps_class_colour(f.gps_class));
  for (const auto& f : run.gps)
    if (f.rejected()) c.cross(v.to_pixel(f.p_world.head<2>()), 4.5, 1.8, palette::kGpsRejectedMark);

  // Trajectories, each clipped to the visible rectangle first (a diverged estimate may be far
  // away); estimates additionally to the ground, the world's extent.
  const Eigen::AlignedBox2d visible = v.world;
  Eigen::AlignedBox2d on_ground = visible.intersection(ground);
  std::vector<Vector2d> gt;
  for (const auto& q : run.groundtruth) gt.push_back(xy(q));
  stroke_clipped(c, v, gt, visible, kGroundTruthWidth, palette::kGroundTruth);
  const Vector2d g_lo = v.to_pixel(on_ground.min()), g_hi = v.to_pixel(on_ground.max());
  if (!on_ground.isEmpty()) {
    c.clip(std::max(p.x0, g_lo.x()), std::max(p.y0, g_hi.y()), std::min(p.x1, g_hi.x()),
           std::min(p.y1, g_lo.y()));
    std::vector<Vector2d> odo;
    for (const auto& q : run.odometry) odo.push_back(xy(q));
    stroke_clipped(c, v, odo, on_ground, kOdometryWidth, palette::kOdometry);
    // The estimate in runs of one mode: segment i -> i+1 has the mode of frame i.
    std::size_t begin = 0;
    for (std::size_t i = 1; i <= run.estimate.size(); ++i) {
      if (i < run.estimate.size() && run.estimate_modes[i] == run.estimate_modes[begin]) continue;
      std::vector<Vector2d> piece;
      for (std::size_t k = begin; k < std::min(i + 1, run.estimate.size()); ++k)
        piece.push_back(xy(run.estimate[k]));
      stroke_clipped(c, v, piece, on_ground, kEstimateWidth, mode_colour(run.estimate_modes[begin]));
      begin = i;
    }
  }
  c.clip(p.x0, p.y0, p.x1, p.y1);
  if (gt.size() >= 2) {
    // Start and end markers, labelled beyond the path's ends (so no label covers the path).
    TextStyle t;
    t.size = 15.0;
    t.colour = palette::kText;
    t.v = VAlign::kMiddle;
    const Vector2d s = v.to_pixel(gt.front()), e = v.to_pixel(gt.back());
    // Unit direction (pixels) from an end of the path to its first pose 20 px away.
    const auto inward = [&](bool from_start) {
      const Vector2d origin = from_start ? s : e;
      for (std::size_t k = 1; k < gt.size(); ++k) {
        const Vector2d d = v.to_pixel(gt[from_start ? k : gt.size() - 1 - k]) - origin;
        if (d.norm() > 20.0) return Vector2d(d.normalized());
      }
      return Vector2d(from_start ? 1.0 : -1.0, 0.0);
    };
    const Vector2d d_start = inward(true), d_end = -inward(false);
    c.ring(s, 9.0, 2.5, palette::kGroundTruth);
    t.h = d_start.x() > 0.0 ? HAlign::kRight : HAlign::kLeft;
    const Vector2d ls = s - 18.0 * d_start;
    c.text("start", ls.x(), ls.y(), t);
    c.fill_rect(e.x() - 6.0, e.y() - 6.0, e.x() + 6.0, e.y() + 6.0, palette::kGroundTruth);
    t.h = d_end.x() > 0.0 ? HAlign::kLeft : HAlign::kRight;
    const Vector2d le = e + 16.0 * d_end;
    c.text("end", le.x(), le.y(), t);
  }
  draw_scale_bar(c, v, to_pixels(v, gt));
  c.clear_clip();
  c.stroke_rect(p.x0, p.y0, p.x1, p.y1, 1.5, palette::kFrame);
  draw_map_ticks(c, v);
}

}  // namespace

TrajectoryLayout trajectory_layout(const RunData& run, ImageSize size) {
  TrajectoryLayout L;
  const Vector2d half = 0.5 * run.scenario.world.ground.size;
  L.ground = Eigen::AlignedBox2d(-half, half);
  const Rect panel{95.0, kTitleHeight + 10.0, size.width - kLegendWidth - 30.0, size.height - 75.0};
  L.legend = Rect{panel.x1 + 25.0, panel.y0, size.width - 15.0, panel.y1};
  // The view holds the ground truth and the planned path; estimates and fixes count only within
  // the ground, so a diverged estimate cannot shrink the world to a dot.
  Eigen::AlignedBox2d content;
  for (const auto& p : run.groundtruth) content.extend(xy(p));
  for (const auto& w : run.scenario.trajectory.waypoints) content.extend(w);
  for (const Trajectory* t : {&run.estimate, &run.odometry})
    for (const auto& p : *t)
      if (L.ground.contains(xy(p))) content.extend(xy(p));
  for (const auto& f : run.gps)
    if (L.ground.contains(Vector2d(f.p_world.head<2>()))) content.extend(Vector2d(f.p_world.head<2>()));
  MapPanels panels = layout_map_panels(content, panel, run);
  L.view = panels.overview;
  L.details = std::move(panels.details);
  return L;
}

Image draw_trajectory_image(Renderer& r, const RunData& run, const RenderOptions& options) {
  const ImageSize size = options.trajectory;
  require_size(size, 1200, 900, "trajectory.png");
  const TrajectoryLayout L = trajectory_layout(run, size);
  const MapView& v = L.view;
  Canvas c(r.gl, r.fonts, size.width, size.height, options.supersample, palette::kBackground);

  TextStyle title;
  title.size = 30.0;
  title.weight = FontWeight::kBold;
  title.colour = palette::kText;
  c.text(title_of(run), v.panel.x0, 46.0, title);
  TextStyle sub;
  sub.size = 19.0;
  sub.colour = palette::kMutedText;
  c.text(subtitle_of(run), v.panel.x0, 82.0, sub);

  draw_map(c, v, run, L.ground, L.details);
  TextStyle caption;
  caption.size = 18.0;
  caption.weight = FontWeight::kBold;
  caption.colour = palette::kText;
  caption.v = VAlign::kBottom;
  for (const MapDetail& d : L.details) {
    c.text(d.caption, d.view.panel.x0, d.view.panel.y0 - 8.0, caption);
    draw_map(c, d.view, run, L.ground);
  }
  draw_side_panel(c, L, run);
  return c.finish();
}

}  // namespace afrlio::tools
