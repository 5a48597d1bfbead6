#include "tools/render/map_details.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "tools/render/plot.hpp"

namespace afrlio::tools {
namespace {

using Eigen::Vector2d;

constexpr double kMinStripShare = 0.28;  // the strip takes at least this share of the panel
constexpr double kTickRoom = 95.0;       // px left of a panel for its y tick labels
constexpr double kBelowRoom = 58.0;      // px under a panel for its x ticks and axis name
constexpr double kCaptionRoom = 34.0;    // px above a detail for its caption
constexpr double kMinDetailPx = 240.0;   // a detail panel narrower or lower than this is left out
constexpr double kMaxAssociationGap = 0.05;  // s between an estimate pose and the ground truth's
constexpr double kMinDetailError = 0.2;      // m: a smaller largest error gets no detail
constexpr double kErrorPx = 24.0;            // the largest error's width in its detail, px
constexpr double kMinDetailExtent = 20.0;    // m across a detail at the least

struct Interest {
  Vector2d centre = Vector2d::Zero();
  std::string caption;
  double error = 0.0;  // m, for the largest error
};

Vector2d xy(const StampedPose& p) { return p.p_world_body.head<2>(); }

// The ground-truth position where the estimate (as drawn) is farthest from it, horizontally, at
// the same time (the earliest of equal errors).
std::optional<Interest> largest_error(const RunData& run) {
  const Trajectory& gt = run.groundtruth;
  std::optional<Interest> best;
  double worst = -1.0, worst_t = 0.0;
  std::size_t j = 0;
  for (const StampedPose& e : run.estimate) {
    while (j + 1 < gt.size() && gt[j + 1].t <= e.t) ++j;
    if (gt.empty()) break;
    std::size_t k = j;
    if (j + 1 < gt.size() && std::abs(gt[j + 1].t - e.t) < std::abs(gt[j].t - e.t)) k = j + 1;
    if (!(std::abs(gt[k].t - e.t) <= kMaxAssociationGap)) continue;
    const double err = (xy(e) - xy(gt[k])).norm();
    if (!(err > worst) || !std::isfinite(err)) continue;  // also NaN
    worst = err;
    worst_t = e.t;
    best = Interest{xy(gt[k]), "", err};
  }
  if (best) best->caption = "largest error: " + format_fixed(worst, 2) + " m at " + format_fixed(worst_t, 1) + " s";
  return best;
}

bool near(const Vector2d& a, const Vector2d& b, double half_extent) {
  return std::abs(a.x() - b.x()) <= half_extent && std::abs(a.y() - b.y()) <= half_extent;
}

// The densest group of rejected fixes: the rejected fix with the most others within
// `half_extent` along each axis (the earliest of equal counts), centred on their mean. Fixes
// within `half_extent` of `away` do not count.
std::optional<Interest> rejected_fixes(const RunData& run, double half_extent, const std::optional<Vector2d>& away) {
  std::vector<Vector2d> rejected;
  std::size_t total = 0;
  for (const GpsFixRecord& f : run.gps) {
    if (!f.rejected()) continue;
    ++total;
    const Vector2d p = f.p_world.head<2>();
    if (p.allFinite() && !(away && near(p, *away, half_extent))) rejected.push_back(p);
  }
  std::size_t best_count = 0;
  Vector2d best_sum = Vector2d::Zero();
  for (const Vector2d& p : rejected) {
    std::size_t count = 0;
    Vector2d sum = Vector2d::Zero();
    for (const Vector2d& q : rejected) {
      if (!near(p, q, half_extent)) continue;
      ++count;
      sum += q;
    }
    if (count > best_count) {
      best_count = count;
      best_sum = sum;
    }
  }
  if (best_count == 0) return std::nullopt;
  return Interest{best_sum / static_cast<double>(best_count),
                  std::to_string(best_count) + " of " + std::to_string(total) + " rejected GNSS fixes"};
}

// The estimate's position at its first switch to radar mode (not within `half_extent` of `away`).
std::optional<Interest> first_radar_switch(const RunData& run, double half_extent, const std::optional<Vector2d>& away) {
  const std::size_t n = std::min(run.estimate.size(), run.estimate_modes.size());
  for (std::size_t i = 1; i < n; ++i) {
    if (run.estimate_modes[i] != OdometryMode::kRadar || run.estimate_modes[i - 1] != OdometryMode::kLidar) continue;
    const Vector2d p = xy(run.estimate[i]);
    if (!p.allFinite() || (away && near(p, *away, half_extent))) continue;
    return Interest{p, "first switch to radar mode at " + format_fixed(run.estimate[i].t, 1) + " s"};
  }
  return std::nullopt;
}

// A view of `world_extent` metres along the panel's longer side, centred on `centre`.
MapView detail_view(const Vector2d& centre, double world_extent, const Rect& panel) {
  MapView v;
  v.panel = panel;
  v.px_per_m = std::max(panel.width(), panel.height()) / world_extent;
  const Vector2d half(0.5 * panel.width() / v.px_per_m, 0.5 * panel.height() / v.px_per_m);
  v.world = Eigen::AlignedBox2d(centre - half, centre + half);
  return v;
}

}  // namespace

MapPanels layout_map_panels(const Eigen::AlignedBox2d& content, const Rect& panel, const RunData& run) {
  MapPanels out;
  out.overview = fit_map_view(content, panel);
  if (content.isEmpty() || !(panel.width() > 0.0) || !(panel.height() > 0.0)) return out;
  // The content's extent as fit_map_view frames it (its margin and minimum).
  const Vector2d framed = framed_size(content);
  const double cw = framed.x(), ch = framed.y();
  const double aspect = panel.width() / panel.height();
  const bool wide = cw / ch > kStripAspectFactor * aspect;
  const bool tall = ch / cw > kStripAspectFactor / aspect;
  if (!wide && !tall) return out;

  // What the details show, in this order, the first two that are apart: the largest error (if
  // large enough to see), the densest group of rejected fixes, the first switch to radar mode;
  // each about an eighth of the scene across (the error closer, to show it 24 px wide).
  const double extent = std::clamp(std::max(cw, ch) / 8.0, 40.0, 300.0);
  std::vector<Interest> interests;
  const auto a = largest_error(run);
  const bool error_shown = a && a->error >= kMinDetailError;
  if (error_shown) interests.push_back(*a);
  // The later ones away from the first detail.
  const auto first = [&]() -> std::optional<Vector2d> {
    if (interests.empty()) return std::nullopt;
    return interests.front().centre;
  };
  if (auto b = rejected_fixes(run, 0.5 * extent, first())) interests.push_back(*b);
  if (interests.size() < 2) {
    if (auto c = first_radar_switch(run, 0.5 * extent, first())) interests.push_back(*c);
  }
  if (interests.empty()) return out;

  const double n = static_cast<double>(interests.size());
  Rect strip = panel;
  std::vector<Rect> slots;
  if (wide) {
    strip.y1 = panel.y0 + std::max(ch * panel.width() / cw, kMinStripShare * panel.height());
    const Rect region{panel.x0, strip.y1 + kBelowRoom + kCaptionRoom, panel.x1, panel.y1};
    const double w = (region.width() - (n - 1.0) * kTickRoom) / n;
    for (std::size_t k = 0; k < interests.size(); ++k) {
      const double x0 = region.x0 + static_cast<double>(k) * (w + kTickRoom);
      slots.push_back(Rect{x0, region.y0, x0 + w, region.y1});
    }
  } else {
    strip.x1 = panel.x0 + std::max(cw * panel.height() / ch, kMinStripShare * panel.width());
    const Rect region{strip.x1 + kTickRoom, panel.y0 + kCaptionRoom, panel.x1, panel.y1};
    const double gap = kBelowRoom + kCaptionRoom;
    const double h = (region.height() - (n - 1.0) * gap) / n;
    for (std::size_t k = 0; k < interests.size(); ++k) {
      const double y0 = region.y0 + static_cast<double>(k) * (h + gap);
      slots.push_back(Rect{region.x0, y0, region.x1, y0 + h});
    }
  }
  if (slots.front().width() < kMinDetailPx || slots.front().height() < kMinDetailPx) return out;

  out.overview = fit_map_view(content, strip);
  for (std::size_t k = 0; k < interests.size(); ++k) {
    MapDetail d;
    d.letter = static_cast<char>('A' + k);
    double e = extent;
    if (k == 0 && error_shown) {
      const double px = std::max(slots[k].width(), slots[k].height());
      e = std::clamp(px * interests[k].error / kErrorPx, kMinDetailExtent, extent);
    }
    d.view = detail_view(interests[k].centre, e, slots[k]);
    d.caption = std::string(1, d.letter) + "  " + interests[k].caption;
    out.details.push_back(std::move(d));
  }
  return out;
}

}  // namespace afrlio::tools
