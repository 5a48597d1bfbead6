#include "sim/polygon.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace afrlio::sim {
namespace {

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// True when p lies inside or on the triangle a-b-c (counter-clockwise).
bool in_triangle(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                 const Eigen::Vector2d& c) {
  return cross2(b - a, p - a) >= 0.0 && cross2(c - b, p - c) >= 0.0 && cross2(a - c, p - a) >= 0.0;
}

}  // namespace

double triangulate_polygon(std::span<const Eigen::Vector3d> points,
                           std::vector<std::array<int, 3>>& out) {
  const int n = static_cast<int>(points.size());
  if (n < 3) return 0.0;
  // Newell's normal: robust for concave and slightly non-planar polygons; its length is twice
  // the area.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) normal += points[i].cross(points[(i + 1) % n]);
  const double area = 0.5 * normal.norm();
  double extent = 0.0;
  for (int i = 1; i < n; ++i) extent = std::max(extent, (points[i] - points[0]).norm());
  if (!(area > 1e-12 * extent * extent) || !std::isfinite(area)) return 0.0;
  if (n == 3) {
    out.push_back({0, 1, 2});
    return area;
  }
  // Project onto the plane that drops the normal's largest axis, keeping counter-clockwise order.
  int drop = 0;
  normal.cwiseAbs().maxCoeff(&drop);
  const int u = (drop + 1) % 3, v = (drop + 2) % 3;
  const double sign = normal[drop] >= 0.0 ? 1.0 : -1.0;
  std::vector<Eigen::Vector2d> p2(n);
  for (int i = 0; i < n; ++i) p2[i] = {points[i][u], sign * points[i][v]};

  std::vector<int> ring(n);
  for (int i = 0; i < n; ++i) ring[i] = i;
  const double eps = 1e-14 * extent * extent;
  int guard = 0;
  while (ring.size() > 3 && guard < 2 * n * n) {
    ++guard;
    const int m = static_cast<int>(ring.size());
    bool clipped = false;
    for (int k = 0; k < m; ++k) {
      const int ia = ring[(k + m - 1) % m], ib = ring[k], ic = ring[(k + 1) % m];
      const double turn = cross2(p2[ib] - p2[ia], p2[ic] - p2[ib]);
      if (turn <= eps) continue;  // reflex or collinear: not an ear
      bool blocked = false;
      for (int j = 0; j < m && !blocked; ++j) {
        const int q = ring[j];
        if (q == ia || q == ib || q == ic) continue;
        blocked = in_triangle(p2[q], p2[ia], p2[ib], p2[ic]);
      }
      if (blocked) continue;
      out.push_back({ia, ib, ic});
      ring.erase(ring.begin() + k);
      clipped = true;
      break;
    }
    if (!clipped) {
      // Only collinear runs (or a self-touching rim) remain: drop a collinear vertex, or fan out
      // what is left.
      bool dropped = false;
      for (int k = 0; k < m && !dropped; ++k) {
        const int ia = ring[(k + m - 1) % m], ib = ring[k], ic = ring[(k + 1) % m];
        if (std::abs(cross2(p2[ib] - p2[ia], p2[ic] - p2[ib])) <= eps) {
          ring.erase(ring.begin() + k);
          dropped = true;
        }
      }
      if (!dropped) {
        for (int k = 1; k + 1 < m; ++k) out.push_back({ring[0], ring[k], ring[k + 1]});
        return area;
      }
    }
  }
  if (ring.size() == 3) {
    const double turn = cross2(p2[ring[1]] - p2[ring[0]], p2[ring[2]] - p2[ring[1]]);
    if (std::abs(turn) > eps) out.push_back({ring[0], ring[1], ring[2]});
  }
  return area;
}

}  // namespace afrlio::sim
