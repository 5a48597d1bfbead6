#include "sim/tunnel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace afrlio::sim {
namespace {

using V3 = Eigen::Vector3d;

// Positions of the features along the axis: the first at half a spacing from the portal, then
// one every spacing, each fully inside the tunnel.
std::vector<double> feature_positions(double length, double spacing, double feature_length) {
  std::vector<double> xs;
  for (double x = 0.5 * spacing; x + 0.5 * feature_length <= length; x += spacing) xs.push_back(x);
  return xs;
}

// The inner face of one wall at lateral offset y = side * w/2, with optional niches (intervals
// along x) recessed by `depth` up to `niche_h`. side = +1 left wall, -1 right wall.
void add_inner_wall(TriangleMesh& m, double side, double length, double half_w, double height,
                    const std::vector<std::pair<double, double>>& niches, double depth,
                    double niche_h) {
  const double y = side * half_w;
  if (niches.empty()) {
    m.add_quad(V3(0, y, 0), V3(length, y, 0), V3(length, y, height), V3(0, y, height));
    return;
  }
  m.add_quad(V3(0, y, niche_h), V3(length, y, niche_h), V3(length, y, height), V3(0, y, height));
  double x0 = 0.0;
  const double yb = side * (half_w + depth);
  for (const auto& [a, b] : niches) {
    if (a > x0) m.add_quad(V3(x0, y, 0), V3(a, y, 0), V3(a, y, niche_h), V3(x0, y, niche_h));
    m.add_quad(V3(a, yb, 0), V3(b, yb, 0), V3(b, yb, niche_h), V3(a, yb, niche_h));  // back
    m.add_quad(V3(a, y, 0), V3(a, yb, 0), V3(a, yb, niche_h), V3(a, y, niche_h));    // sides
    m.add_quad(V3(b, y, 0), V3(b, yb, 0), V3(b, yb, niche_h), V3(b, y, niche_h));
    m.add_quad(V3(a, y, niche_h), V3(b, y, niche_h), V3(b, yb, niche_h), V3(a, yb, niche_h));
    x0 = b;
  }
  if (x0 < length)
    m.add_quad(V3(x0, y, 0), V3(length, y, 0), V3(length, y, niche_h), V3(x0, y, niche_h));
}

}  // namespace

Eigen::Isometry3d tunnel_pose(const TunnelConfig& tunnel) {
  const Eigen::Vector2d axis = tunnel.to - tunnel.from;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(std::atan2(axis.y(), axis.x()), V3::UnitZ()).toRotationMatrix();
  T.translation() = V3(tunnel.from.x(), tunnel.from.y(), 0.0);
  return T;
}

TunnelGeometry build_tunnel(const TunnelConfig& tunnel) {
  const double L = (tunnel.to - tunnel.from).norm();
  const double hw = 0.5 * tunnel.width, h = tunnel.height, th = tunnel.wall_thickness;
  const double ow = hw + th, oh = h + th;
  TunnelGeometry g;
  TriangleMesh& m = g.shell;

  std::vector<std::pair<double, double>> niches;
  const double niche_depth = kNicheDepthFraction * th;
  const double niche_h = std::min(kNicheHeight, 0.8 * h);
  if (tunnel.feature == TunnelFeature::kNiches) {
    const double len = std::min(kNicheLength, 0.5 * tunnel.feature_spacing);
    for (const double x : feature_positions(L, tunnel.feature_spacing, len))
      niches.emplace_back(x - 0.5 * len, x + 0.5 * len);
  }
  add_inner_wall(m, +1.0, L, hw, h, niches, niche_depth, niche_h);
  add_inner_wall(m, -1.0, L, hw, h, niches, niche_depth, niche_h);
  m.add_quad(V3(0, -hw, h), V3(L, -hw, h), V3(L, hw, h), V3(0, hw, h));  // ceiling
  m.add_quad(V3(0, ow, 0), V3(L, ow, 0), V3(L, ow, oh), V3(0, ow, oh));  // outer walls
  m.add_quad(V3(0, -ow, 0), V3(L, -ow, 0), V3(L, -ow, oh), V3(0, -ow, oh));
  m.add_quad(V3(0, -ow, oh), V3(L, -ow, oh), V3(L, ow, oh), V3(0, ow, oh));  // roof
  for (const double x : {0.0, L}) {  // portal faces: the cross-section of walls and ceiling
    m.add_quad(V3(x, hw, 0), V3(x, ow, 0), V3(x, ow, h), V3(x, hw, h));
    m.add_quad(V3(x, -hw, 0), V3(x, -ow, 0), V3(x, -ow, h), V3(x, -hw, h));
    m.add_quad(V3(x, -ow, h), V3(x, ow, h), V3(x, ow, oh), V3(x, -ow, oh));
  }
  g.floor.add_quad(V3(0, -hw, 0), V3(L, -hw, 0), V3(L, hw, 0), V3(0, hw, 0));
  const Eigen::Isometry3d T_world_tunnel = tunnel_pose(tunnel);
  m.transform(T_world_tunnel);
  g.floor.transform(T_world_tunnel);

  const auto add_box = [&](const V3& center, const V3& half, const MaterialConfig& material) {
    Eigen::Isometry3d T = T_world_tunnel;
    T.translation() = T_world_tunnel * center;
    g.boxes.push_back({T, half, material});
  };
  if (tunnel.feature == TunnelFeature::kPillars) {
    const double depth = std::min(kPillarDepth, 0.25 * tunnel.width);
    for (const double x : feature_positions(L, tunnel.feature_spacing, kPillarLength))
      for (const double side : {1.0, -1.0})
        add_box(V3(x, side * (hw - 0.5 * depth), 0.5 * h),
                V3(0.5 * kPillarLength, 0.5 * depth, 0.5 * h), tunnel.material);
  } else if (tunnel.feature == TunnelFeature::kLamps) {
    for (const double x : feature_positions(L, tunnel.feature_spacing, kLampLength))
      add_box(V3(x, 0.0, h - 0.5 * kLampHeight),
              V3(0.5 * kLampLength, 0.5 * kLampWidth, 0.5 * kLampHeight), kLampMaterial);
  }
  return g;
}

std::array<Eigen::Vector2d, 4> tunnel_footprint(const TunnelConfig& tunnel) {
  const Eigen::Vector2d axis = (tunnel.to - tunnel.from).normalized();
  const Eigen::Vector2d lateral(-axis.y(), axis.x());
  const Eigen::Vector2d off = (0.5 * tunnel.width + tunnel.wall_thickness) * lateral;
  return {tunnel.from - off, tunnel.to - off, tunnel.to + off, tunnel.from + off};
}

bool footprints_overlap(const std::array<Eigen::Vector2d, 4>& a,
                        const std::array<Eigen::Vector2d, 4>& b) {
  // Separating axis theorem: the edge normals of both rectangles are the candidate axes.
  const auto separated_on = [&](const Eigen::Vector2d& axis) {
    double amin = std::numeric_limits<double>::infinity(), amax = -amin;
    double bmin = amin, bmax = -amin;
    for (const auto& p : a) {
      amin = std::min(amin, axis.dot(p));
      amax = std::max(amax, axis.dot(p));
    }
    for (const auto& p : b) {
      bmin = std::min(bmin, axis.dot(p));
      bmax = std::max(bmax, axis.dot(p));
    }
    const double tol = 1e-9 * (1.0 + std::abs(amax) + std::abs(bmax));
    return amax <= bmin + tol || bmax <= amin + tol;
  };
  for (const auto* poly : {&a, &b})
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d e = (*poly)[(i + 1) % 4] - (*poly)[i];
      if (separated_on(Eigen::Vector2d(-e.y(), e.x()).normalized())) return false;
    }
  return true;
}

}  // namespace afrlio::sim
