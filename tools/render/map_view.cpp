#include "tools/render/map_view.hpp"

#include <algorithm>
#include <cmath>

namespace afrlio::tools {

namespace {

Eigen::AlignedBox2d non_empty(const Eigen::AlignedBox2d& content) {
  return content.isEmpty() ? Eigen::AlignedBox2d(Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()) : content;
}

}  // namespace

Eigen::Vector2d framed_size(const Eigen::AlignedBox2d& content, double min_extent_m) {
  const Eigen::Vector2d size = non_empty(content).sizes();
  const double margin = std::max(8.0, 0.06 * size.maxCoeff());
  return {std::max(size.x() + 2.0 * margin, min_extent_m), std::max(size.y() + 2.0 * margin, min_extent_m)};
}

MapView fit_map_view(const Eigen::AlignedBox2d& content, const Rect& panel, double min_extent_m) {
  const Eigen::Vector2d centre = non_empty(content).center();
  const Eigen::Vector2d framed = framed_size(content, min_extent_m);
  double w = framed.x();
  double h = framed.y();
  const double aspect = panel.width() / panel.height();
  if (w / h > aspect) {
    h = w / aspect;
  } else {
    w = h * aspect;
  }
  MapView v;
  v.panel = panel;
  v.world = Eigen::AlignedBox2d(centre - 0.5 * Eigen::Vector2d(w, h), centre + 0.5 * Eigen::Vector2d(w, h));
  v.px_per_m = panel.width() / w;
  return v;
}

std::vector<std::vector<Eigen::Vector2d>> clip_polyline(const std::vector<Eigen::Vector2d>& pts,
                                                        const Eigen::AlignedBox2d& box) {
  std::vector<std::vector<Eigen::Vector2d>> pieces;
  std::vector<Eigen::Vector2d> current;
  const auto flush = [&] {
    if (current.size() >= 2) pieces.push_back(std::move(current));
    current.clear();
  };
  if (pts.size() == 1 && box.contains(pts[0])) return {{pts[0]}};
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Eigen::Vector2d a = pts[i - 1], d = pts[i] - pts[i - 1];
    double t0 = 0.0, t1 = 1.0;
    bool visible = true;
    for (int axis = 0; axis < 2 && visible; ++axis) {
      for (const double sign : {-1.0, 1.0}) {
        // sign -1: a + t d >= min; sign +1: a + t d <= max.
        const double p = sign * d[axis];
        const double q = sign < 0 ? a[axis] - box.min()[axis] : box.max()[axis] - a[axis];
        if (p == 0.0) {
          if (q < 0.0) visible = false;
        } else {
          const double r = q / p;
          if (p < 0.0) t0 = std::max(t0, r);
          else t1 = std::min(t1, r);
        }
      }
      if (t0 > t1) visible = false;
    }
    if (!visible) {
      flush();
      continue;
    }
    const Eigen::Vector2d p0 = a + t0 * d, p1 = a + t1 * d;
    if (current.empty() || t0 > 0.0) {
      flush();
      current.push_back(p0);
    }
    current.push_back(p1);
    if (t1 < 1.0) flush();
  }
  flush();
  return pieces;
}

std::vector<Eigen::Vector2d> to_pixels(const MapView& v, const std::vector<Eigen::Vector2d>& p_world) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(p_world.size());
  for (const auto& p : p_world) out.push_back(v.to_pixel(p));
  return out;
}

}  // namespace afrlio::tools
