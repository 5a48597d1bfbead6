#pragma once
// Straight tunnels: two walls and a ceiling with a given wall thickness, open at both portals,
// with optional regular features (pillars, niches or lamps every `feature_spacing` m), and a
// floor (the road, at z = 0 like the ground, so a tunnel beyond the ground still has one).
// Geometry is exact: every surface is planar.
#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/config.hpp"
#include "sim/mesh.hpp"

namespace afrlio::sim {

// An oriented box that belongs to a tunnel (a pillar or a lamp), with its own material.
struct TunnelBox {
  Eigen::Isometry3d T_world_box = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  MaterialConfig material;
};

struct TunnelGeometry {
  TriangleMesh shell;            // walls, ceiling, roof, portal faces and niches, world frame
  TriangleMesh floor;            // the road between the walls, z = 0
  std::vector<TunnelBox> boxes;  // pillars or lamps
};

// Feature sizes (m). Pillars stand against both walls, niches are recesses in both walls,
// lamps hang from the ceiling on the centre line.
inline constexpr double kPillarLength = 0.6, kPillarDepth = 0.4;
inline constexpr double kNicheLength = 2.0, kNicheHeight = 2.5, kNicheDepthFraction = 0.8;
inline constexpr double kLampLength = 1.2, kLampWidth = 0.3, kLampHeight = 0.15;
// Lamps: bright diffuse metal housings, weak radar reflectors.
inline const MaterialConfig kLampMaterial{0.9, 0.5, false};

// T_world_tunnel: x along the axis from `from` to `to`, z up, origin at `from` on the ground.
Eigen::Isometry3d tunnel_pose(const TunnelConfig& tunnel);

// Builds the geometry of a validated tunnel.
TunnelGeometry build_tunnel(const TunnelConfig& tunnel);

// The outer footprint on the ground (walls included), corners in order.
std::array<Eigen::Vector2d, 4> tunnel_footprint(const TunnelConfig& tunnel);

// True when two footprints share interior area (touching edges do not count).
bool footprints_overlap(const std::array<Eigen::Vector2d, 4>& a,
                        const std::array<Eigen::Vector2d, 4>& b);

}  // namespace afrlio::sim
