#include "sim/ray_bench.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace afrlio::sim {

void vlp16_scan(const Eigen::Isometry3d& T_world_lidar, double t0, double rate_hz, double max_range,
                int azimuths, std::vector<sensors::Ray>& out) {
  if (azimuths < 1 || !(rate_hz > 0.0))
    throw std::invalid_argument("vlp16_scan: azimuths must be >= 1 and rate_hz > 0");
  constexpr int kBeams = 16;
  const double deg = std::numbers::pi / 180.0;
  out.resize(static_cast<std::size_t>(azimuths) * kBeams);
  const Eigen::Matrix3d R = T_world_lidar.linear();
  const Eigen::Vector3d origin = T_world_lidar.translation();
  for (int k = 0; k < azimuths; ++k) {
    const double az = 2.0 * std::numbers::pi * k / azimuths;
    const double t = t0 + k / (rate_hz * azimuths);
    for (int b = 0; b < kBeams; ++b) {
      const double el = (-15.0 + 2.0 * b) * deg;
      sensors::Ray& ray = out[static_cast<std::size_t>(k) * kBeams + b];
      ray.origin = origin;
      ray.direction = (R * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                           std::sin(el)))
                          .normalized();
      ray.max_range = max_range;
      ray.t = t;
    }
  }
}

HitComparison compare_hits(std::span<const sensors::RayHit> a, std::span<const sensors::RayHit> b,
                           double tolerance) {
  if (a.size() != b.size()) throw std::invalid_argument("compare_hits: sizes differ");
  HitComparison c;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].hit != b[i].hit) {
      ++c.mismatched;
      continue;
    }
    if (!a[i].hit) continue;
    ++c.both_hit;
    const double diff = std::abs(a[i].range - b[i].range);
    c.max_range_difference = std::max(c.max_range_difference, diff);
    if (diff > tolerance) ++c.mismatched;
  }
  return c;
}

}  // namespace afrlio::sim
