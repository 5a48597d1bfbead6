#pragma once
// DBSCAN (Ester et al. 1996, "A density-based algorithm for discovering clusters"), the textbook
// algorithm: a point is core when at least min_points points (itself included) lie in its
// neighbourhood; clusters are the density-connected sets grown from core points, started in index
// order; a border point (in a core point's neighbourhood, not core itself) keeps the first cluster
// that reaches it (the rule as Schubert et al. 2017 restate it); all other points are noise.
// Neighbourhood: |p_i - p_j| <= eps and, when speeds are given, |s_i - s_j| <= eps_speed.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "fusion/preprocess_config.hpp"

namespace afrlio::fusion {

inline constexpr int kDbscanNoise = -1;

struct DbscanResult {
  std::vector<int> cluster;         // per point: cluster id 0..num_clusters-1, or kDbscanNoise
  std::vector<std::uint8_t> core;   // per point: 1 when a core point
  int num_clusters = 0;
};

// The neighbourhood predicate, shared by the kd-tree search and any brute-force check.
inline double dbscan_squared_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
  return dx * dx + dy * dy + dz * dz;
}

// speeds: empty (positions only) or one value per point (the Doppler gate). Neighbour search with
// a nanoflann kd-tree. Throws std::invalid_argument on a bad config, mismatched sizes or a
// non-finite input.
DbscanResult dbscan(std::span<const Eigen::Vector3d> points, std::span<const double> speeds,
                    const DbscanConfig& config);

}  // namespace afrlio::fusion
