#pragma once
// Helpers for measuring the ray engine: the VLP-16 pattern and a hit-by-hit comparison of two
// ray casters (used by `afrlio bench rays` and the ray benchmarks).
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "sensors/ray.hpp"

namespace afrlio::sim {

// One VLP-16 turn (anchors.md): 16 beams at -15..+15 deg in 2 deg steps, `azimuths` firings per
// turn, from the lidar pose T_world_lidar. Firing k (16 rays) is at time t0 + k * period /
// azimuths, period = 1 / rate_hz. Replaces the contents of `out`.
void vlp16_scan(const Eigen::Isometry3d& T_world_lidar, double t0, double rate_hz, double max_range,
                int azimuths, std::vector<sensors::Ray>& out);

struct HitComparison {
  std::size_t mismatched = 0;  // hit/miss disagree, or both hit and ranges differ > tolerance
  std::size_t both_hit = 0;
  double max_range_difference = 0.0;  // m, over the rays both hit (mismatches included)
};

HitComparison compare_hits(std::span<const sensors::RayHit> a, std::span<const sensors::RayHit> b,
                           double tolerance);

}  // namespace afrlio::sim
