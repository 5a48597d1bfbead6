// The front end's per-frame shortcuts give what the long way gives: the downsamplers' voxel
// counts (the degeneracy weights) against counting the raw points, their LiDAR-point input
// against vectors, the feature extraction into
// reused buffers against a fresh one, kNN in 2 m cells (the scan map) against 1 m cells, and the
// shared PCA plane against both models' fits.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <span>
#include <tuple>

#include <gtest/gtest.h>

#include "fusion/lidar_features.hpp"
#include "fusion/odometry_downsample.hpp"
#include "fusion/odometry_lidar_model.hpp"
#include "fusion/point_to_plane.hpp"
#include "fusion/voxel_map.hpp"
#include "sensors/rng.hpp"

namespace afrlio::fusion {
namespace {

std::vector<Eigen::Vector3d> cloud(sensors::Rng& rng, int n, double extent) {
  std::uniform_real_distribution<double> u(-extent, extent);
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(n));
  for (auto& p : out) p = Eigen::Vector3d(u(rng), u(rng), 0.3 * u(rng));
  return out;
}

// Raw points per leaf of `leaf` m, counted the long way.
std::map<std::tuple<long, long, long>, std::size_t> leaf_counts(const std::vector<Eigen::Vector3d>& pts, double leaf) {
  std::map<std::tuple<long, long, long>, std::size_t> n;
  for (const auto& p : pts) {
    ++n[{std::lround(std::floor(p.x() / leaf)), std::lround(std::floor(p.y() / leaf)), std::lround(std::floor(p.z() / leaf))}];
  }
  return n;
}

std::size_t expected_count(const std::map<std::tuple<long, long, long>, std::size_t>& n, const Eigen::Vector3d& p,
                           double leaf) {
  const auto it = n.find({std::lround(std::floor(p.x() / leaf)), std::lround(std::floor(p.y() / leaf)),
                          std::lround(std::floor(p.z() / leaf))});
  return it == n.end() ? 0 : it->second;
}

TEST(FrontEndBuffers, DownsamplerCountsAreTheRawReturnsOfEachVoxel) {
  sensors::Rng rng(3);
  const std::vector<Eigen::Vector3d> raw = cloud(rng, 20000, 6.0);
  const double leaf = 0.5;
  const auto truth = leaf_counts(raw, leaf);
  VoxelDownsampler centroids(leaf);
  NearestToCentroidDownsampler measured(leaf);
  std::vector<Eigen::Vector3d> a, b;
  centroids.apply(raw, a);
  measured.apply(raw, b);
  ASSERT_EQ(a.size(), truth.size());
  ASSERT_EQ(b.size(), truth.size());
  std::size_t total = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(centroids.count_at(a[i], i), expected_count(truth, a[i], leaf));
    ASSERT_EQ(centroids.count_at(a[i]), centroids.count_at(a[i], i));  // the hint only saves a lookup
    ASSERT_EQ(measured.count_at(b[i], i), expected_count(truth, b[i], leaf));
    total += centroids.count_at(a[i], i);
  }
  EXPECT_EQ(total, raw.size());
  // A wrong hint still finds the right voxel; an empty voxel counts 0.
  EXPECT_EQ(centroids.count_at(a[0], 1), expected_count(truth, a[0], leaf));
  EXPECT_EQ(centroids.count_at(Eigen::Vector3d(100.0, 0.0, 0.0), 0), 0u);
  EXPECT_EQ(measured.count_at(Eigen::Vector3d(100.0, 0.0, 0.0)), 0u);
}

// The front end downsamples its scan straight from the LiDAR points: the same voxels, centroids,
// chosen points and counts, to the bit, as from the points copied into vectors first (a NaN
// point dropped either way).
TEST(FrontEndBuffers, DownsamplersTakeScanPointsAsTheyTakeVectors) {
  sensors::Rng rng(5);
  const std::vector<Eigen::Vector3d> raw = cloud(rng, 5000, 6.0);
  std::vector<sensors::LidarPoint> scan(raw.size());
  std::vector<Eigen::Vector3d> xyz(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    scan[i].x = static_cast<float>(raw[i].x());
    scan[i].y = static_cast<float>(raw[i].y());
    scan[i].z = static_cast<float>(raw[i].z());
    scan[i].ring = static_cast<std::uint16_t>(i % 16);
    if (i == 17) scan[i].y = std::numeric_limits<float>::quiet_NaN();
    xyz[i] = Eigen::Vector3d(scan[i].x, scan[i].y, scan[i].z);
  }
  VoxelDownsampler c1(0.5), c2(0.5);
  NearestToCentroidDownsampler m1(0.5), m2(0.5);
  std::vector<Eigen::Vector3d> a1, a2, b1, b2;
  c1.apply(xyz, a1);
  c2.apply(std::span<const sensors::LidarPoint>(scan), a2);
  m1.apply(xyz, b1);
  m2.apply(std::span<const sensors::LidarPoint>(scan), b2);
  ASSERT_GT(a1.size(), 100u);
  ASSERT_EQ(a1, a2);
  ASSERT_EQ(b1, b2);
  for (std::size_t i = 0; i < a1.size(); ++i) {
    ASSERT_EQ(c1.count_at(a1[i], i), c2.count_at(a2[i], i));
    ASSERT_EQ(m1.count_at(b1[i], i), m2.count_at(b2[i], i));
  }
}

TEST(FrontEndBuffers, KnnInTwoMetreCellsFindsTheSameNeighbours) {
  sensors::Rng rng(5);
  const std::vector<Eigen::Vector3d> pts = cloud(rng, 6000, 15.0);
  VoxelMap fine(VoxelMapConfig{0.5, 2, 1e6, 1e6, false});
  VoxelMap coarse(VoxelMapConfig{0.5, 4, 1e6, 1e6, false});
  fine.insert(pts);
  coarse.insert(pts);
  ASSERT_EQ(fine.size(), coarse.size());  // the leaves decide what is kept, not the cells
  std::uniform_real_distribution<double> u(-15.0, 15.0);
  Neighbours nf, nc;
  for (int q = 0; q < 500; ++q) {
    const Eigen::Vector3d query(u(rng), u(rng), 0.3 * u(rng));
    for (const auto& [k, r] : {std::pair{5, std::sqrt(5.0)}, std::pair{16, 4.0}}) {
      fine.knn(query, k, r, nf);
      coarse.knn(query, k, r, nc);
      ASSERT_EQ(nf.count, nc.count);
      for (int i = 0; i < nf.count; ++i) ASSERT_EQ(nf.squared_distances[i], nc.squared_distances[i]);
    }
  }
}

TEST(FrontEndBuffers, FeaturesIntoReusedBuffersEqualAFreshExtraction) {
  sensors::Rng rng(7);
  std::normal_distribution<double> noise(0.0, 0.03);
  LidarFeatures reused;
  FeatureScratch scratch;
  for (int scan = 0; scan < 3; ++scan) {
    // Rings round a box room, a different size each scan (the buffers shrink and grow).
    std::vector<sensors::LidarPoint> pts;
    const double half = 5.0 + 3.0 * scan;
    for (int ring = 0; ring < 16 - 4 * scan; ++ring) {
      for (int j = 0; j < 900; ++j) {
        const double az = 2.0 * M_PI * j / 900.0;
        const double c = std::cos(az), s = std::sin(az);
        const double range = half / std::max(std::abs(c), std::abs(s)) + noise(rng);
        sensors::LidarPoint p;
        p.x = static_cast<float>(range * c);
        p.y = static_cast<float>(range * s);
        p.z = static_cast<float>(-1.0 + 0.1 * ring);
        p.ring = static_cast<std::uint16_t>(ring);
        pts.push_back(p);
      }
    }
    const LidarFeatures fresh = extract_features(pts, {});
    extract_features(pts, {}, reused, scratch);
    EXPECT_EQ(reused.type, fresh.type);
    EXPECT_EQ(reused.smoothness, fresh.smoothness);
    EXPECT_EQ(reused.edge_indices, fresh.edge_indices);
    EXPECT_EQ(reused.planar_indices, fresh.planar_indices);
    EXPECT_EQ(reused.n_valid, fresh.n_valid);
    EXPECT_TRUE(std::is_sorted(reused.planar_indices.begin(), reused.planar_indices.end()));
    EXPECT_GT(reused.planar_indices.size(), pts.size() / 2);  // walls
    EXPECT_GT(reused.edge_indices.size(), 0u);                // the room's corners
  }
}

TEST(FrontEndBuffers, BothModelsFitTheSamePcaPlane) {
  sensors::Rng rng(11);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  const Eigen::Vector3d n_true = Eigen::Vector3d(0.2, -0.1, 1.0).normalized();
  const Eigen::Vector3d e1 = n_true.unitOrthogonal(), e2 = n_true.cross(e1);
  Neighbours nb;
  nb.count = 8;
  for (int i = 0; i < nb.count; ++i) {  // a 3 x 3 patch of 0.5 m (less one corner), jittered
    const double a = 0.5 * (i % 3 - 1) + 0.1 * u(rng), b = 0.5 * (i / 3 - 1) + 0.1 * u(rng);
    const Eigen::Vector3d p = Eigen::Vector3d(3.0, 1.0, 0.5) + a * e1 + b * e2 + noise(rng) * n_true;
    nb.points[static_cast<std::size_t>(i)] = p.cast<float>();
  }
  const auto pca = neighbour_pca(nb);
  ASSERT_TRUE(pca);
  EXPECT_LE(pca->eigenvalues(0), pca->eigenvalues(1));
  EXPECT_LE(pca->eigenvalues(1), pca->eigenvalues(2));
  const auto plane = pca_plane(nb, *pca, 0.1);
  ASSERT_TRUE(plane);
  EXPECT_GT(std::abs(plane->normal.dot(n_true)), 0.99);
  EXPECT_LT(plane->rms, 0.03);
  const auto p2p = fit_plane(nb, 5, 0.1);
  const auto lidar = LidarPlaneModel::fit(nb, PointToPlaneConfig{.neighbours = 8}, 0.3);
  ASSERT_TRUE(p2p && lidar);
  // The same plane to the last bit: one fit, two callers.
  EXPECT_EQ(p2p->normal, plane->normal);
  EXPECT_EQ(lidar->plane.normal, plane->normal);
  EXPECT_EQ(p2p->offset, lidar->plane.offset);
  EXPECT_EQ(p2p->rms, lidar->plane.rms);
  EXPECT_EQ(lidar->centroid, pca->centroid);
  // A neighbour 0.5 m off the plane rejects it; fewer than three points make no PCA.
  Neighbours off = nb;
  off.points[0] += (0.5 * n_true).cast<float>();
  EXPECT_FALSE(pca_plane(off, *neighbour_pca(off), 0.1));
  Neighbours two = nb;
  two.count = 2;
  EXPECT_FALSE(neighbour_pca(two));
}

}  // namespace
}  // namespace afrlio::fusion
