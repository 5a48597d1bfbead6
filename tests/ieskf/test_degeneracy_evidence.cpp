// The geometric degeneracy test's normal scatter (fusion/degeneracy_evidence.hpp) on a corridor
// whose true normals are all across its axis: the leaf fits must find no normal along it.
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "fusion/degeneracy_evidence.hpp"
#include "fusion/degradation_detector.hpp"
#include "fusion/voxel_map.hpp"
#include "sensors/rng.hpp"

namespace afrlio::fusion {
namespace {

constexpr double kHalfWidth = 3.0;   // walls at y = +-3 m
constexpr double kGround = -0.75;    // the sensor 0.75 m above the ground
constexpr double kHeight = 4.0;      // the walls' tops, m above the sensor

// One VLP-16 scan (16 rings 2 deg apart from -15 deg, 0.2 deg in azimuth, +-3 cm range noise)
// from the middle of a corridor along x: two walls 15 m long either way and the ground, which
// runs on past the corridor's open ends. Every true normal is along y or z.
std::vector<Eigen::Vector3d> corridor(sensors::Rng& rng) {
  std::normal_distribution<double> noise(0.0, 0.03);
  constexpr double kDeg = M_PI / 180.0;
  std::vector<Eigen::Vector3d> points;
  for (int ring = 0; ring < 16; ++ring) {
    const double e = (-15.0 + 2.0 * ring) * kDeg;
    for (int k = 0; k < 1800; ++k) {
      const double a = 0.2 * k * kDeg;
      const Eigen::Vector3d u(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
      double range = 100.0;
      bool hit = false;
      if (u.z() < 0.0) {  // the ground
        const double t = kGround / u.z();
        if (t < range && std::abs(t * u.x()) <= 50.0) range = t, hit = true;
      }
      if (u.y() != 0.0) {  // the wall the ray heads for
        const double t = (u.y() > 0.0 ? kHalfWidth : -kHalfWidth) / u.y();
        const Eigen::Vector3d q = t * u;
        if (t < range && std::abs(q.x()) <= 15.0 && q.z() >= kGround && q.z() <= kHeight) range = t, hit = true;
      }
      if (hit) points.push_back((range + noise(rng)) * u);
    }
  }
  return points;
}

struct Scene {
  std::vector<Eigen::Vector3d> centroids;
  std::vector<double> returns;
  VoxelDownsampler leaves{0.5, /*track_spread=*/true};
  VoxelMap scan_map{VoxelMapConfig{0.5, 4, 1e6, 1e6, false}};
  VoxelMap no_map;
};

void build(const std::vector<Eigen::Vector3d>& points, Scene& s) {
  s.leaves.apply(points, s.centroids);
  for (std::size_t i = 0; i < s.centroids.size(); ++i) {
    s.returns.push_back(static_cast<double>(s.leaves.count_at(s.centroids[i], i)));
  }
  s.scan_map.insert(s.centroids);
}

DegeneracyScatterConfig config() {
  DegeneracyScatterConfig c;
  c.scan_fit.neighbours = 5;
  c.stride = 1;
  c.max_weight = 30.0;
  return c;
}

TEST(DegeneracyEvidence, LeafFitsSeeNoNormalAlongACorridor) {
  sensors::Rng rng(3);
  Scene s;
  build(corridor(rng), s);
  const DegeneracyScatterConfig c = config();
  const DegeneracyScatter with_leaves = degeneracy_normal_scatter(
      s.scan_map, s.centroids, s.returns, s.no_map, Eigen::Isometry3d::Identity(), c, &s.leaves);
  const DegeneracyScatter without = degeneracy_normal_scatter(s.scan_map, s.centroids, s.returns, s.no_map,
                                                              Eigen::Isometry3d::Identity(), c);
  // The near voxels are planes of their own returns (392 of 1794), some at the feet two surfaces;
  // some neighbourhood planes are off their voxels' returns (across a foot).
  EXPECT_GT(with_leaves.leaf_planes, static_cast<int>(s.centroids.size()) / 5);
  EXPECT_GT(with_leaves.leaf_edges, 0);
  EXPECT_GT(with_leaves.off_surface, 0);
  // The truth's H has nothing along x: the smallest normalised eigenvalue is (nearly) zero with
  // the leaf fits, both weighted and not.
  const double eig_leaves = min_normalized_eigenvalue(with_leaves.scatter);
  EXPECT_LT(eig_leaves, 1e-3);
  EXPECT_LT(min_normalized_eigenvalue(with_leaves.scan_only), 1e-3);
  // The neighbourhood fits alone find planes across the feet (normals along x): more along x.
  const double eig_without = min_normalized_eigenvalue(without.scatter);
  EXPECT_GT(eig_without, 2.0 * eig_leaves) << eig_without << " vs " << eig_leaves;
  std::printf("corridor: min normalised eigenvalue %.5f with leaf fits, %.5f without\n", eig_leaves, eig_without);
}

TEST(DegeneracyEvidence, SparseVoxelsKeepTheNeighbourhoodFits) {
  // A point whose voxel holds fewer than leaf_min_returns returns is fitted and kept as without
  // the leaves: with the threshold above every voxel's count, the scatter is the same to the bit.
  sensors::Rng rng(5);
  Scene s;
  build(corridor(rng), s);
  DegeneracyScatterConfig c = config();
  c.leaf_min_returns = 1 << 30;
  const DegeneracyScatter with_leaves = degeneracy_normal_scatter(
      s.scan_map, s.centroids, s.returns, s.no_map, Eigen::Isometry3d::Identity(), c, &s.leaves);
  const DegeneracyScatter without = degeneracy_normal_scatter(s.scan_map, s.centroids, s.returns, s.no_map,
                                                              Eigen::Isometry3d::Identity(), c);
  EXPECT_EQ(with_leaves.leaf_planes + with_leaves.leaf_edges + with_leaves.off_surface, 0);
  EXPECT_EQ(with_leaves.scatter, without.scatter);
  EXPECT_EQ(with_leaves.scan_planes, without.scan_planes);
}

TEST(DegeneracyEvidence, LeavesAndConfigAreChecked) {
  sensors::Rng rng(4);
  Scene s;
  build(corridor(rng), s);
  const std::vector<Eigen::Vector3d> fewer(s.centroids.begin(), s.centroids.end() - 1);
  const std::vector<double> fewer_returns(s.returns.begin(), s.returns.end() - 1);
  EXPECT_THROW(degeneracy_normal_scatter(s.scan_map, fewer, fewer_returns, s.no_map, Eigen::Isometry3d::Identity(),
                                         config(), &s.leaves),
               std::invalid_argument);
  VoxelDownsampler untracked(0.5);
  std::vector<Eigen::Vector3d> out;
  untracked.apply(s.centroids, out);
  EXPECT_THROW(degeneracy_normal_scatter(s.scan_map, s.centroids, s.returns, s.no_map, Eigen::Isometry3d::Identity(),
                                         config(), &untracked),
               std::invalid_argument);
  DegeneracyScatterConfig bad = config();
  bad.leaf_min_returns = 2;
  EXPECT_THROW(degeneracy_normal_scatter(s.scan_map, s.centroids, s.returns, s.no_map, Eigen::Isometry3d::Identity(),
                                         bad),
               std::invalid_argument);
}

}  // namespace
}  // namespace afrlio::fusion
