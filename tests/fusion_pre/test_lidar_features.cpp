// Edge and planar points per ring on synthetic VLP-16 scans with 3 cm range noise: corners of a
// room are edges and its walls planar; a tunnel tube has almost no edges; a cloud of random
// ranges (smoke) has almost no features at all.
#include <gtest/gtest.h>

#include <cstdio>

#include "fusion/lidar_features.hpp"
#include "synthetic.hpp"

namespace afrlio::fusion {
namespace {

Eigen::Isometry3d pose_at(double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.0, 0.0, z);
  return T;
}

test::Scene room() {
  test::Scene s;
  s.ground_z = 0.0;
  s.boxes.push_back(test::static_box({-20, -15, 0}, {30, -14, 6}, 1));
  s.boxes.push_back(test::static_box({-20, 14, 0}, {30, 15, 6}, 2));
  s.boxes.push_back(test::static_box({-21, -15, 0}, {-20, 15, 6}, 3));
  s.boxes.push_back(test::static_box({30, -15, 0}, {31, 15, 6}, 4));
  for (int k = 0; k < 6; ++k)
    s.boxes.push_back(test::static_box({-10.0 + 6 * k, 5, 0}, {-9.0 + 6 * k, 6, 3}, 10 + k));
  return s;
}

// Distance from x to the nearest of the 12 edges of a box.
double box_edge_distance(const Eigen::Vector3d& x, const test::Box& b) {
  double best = test::kInf;
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        Eigen::Vector3d p;
        p[a1] = i ? b.hi[a1] : b.lo[a1];
        p[a2] = j ? b.hi[a2] : b.lo[a2];
        p[axis] = std::clamp(x[axis], b.lo[axis], b.hi[axis]);
        best = std::min(best, (x - p).norm());
      }
  }
  return best;
}

TEST(LidarFeatures, RoomCornersAreEdgesWallsArePlanar) {
  std::mt19937_64 rng(3);
  const test::Scene s = room();
  test::ScanTruth truth;
  const sensors::LidarScan scan =
      test::vlp16_scan(s, [](double) { return pose_at(0.7); }, 0.0, 0.03, rng, &truth);
  const LidarFeatures f = extract_features(scan.points, {});
  ASSERT_EQ(f.type.size(), scan.points.size());
  int near_edge = 0;
  for (int i : f.edge_indices) {
    double d = test::kInf;
    for (const test::Box& b : s.boxes) d = std::min(d, box_edge_distance(truth.world[i], b));
    near_edge += d < 0.6;
  }
  int planar_on_edge = 0;
  for (int i : f.planar_indices) {
    double d = test::kInf;
    for (const test::Box& b : s.boxes) d = std::min(d, box_edge_distance(truth.world[i], b));
    planar_on_edge += d < 0.05;
  }
  const double edge_precision = double(near_edge) / f.edge_indices.size();
  std::printf("room: %zu points, %zu valid, edge %.4f (precision %.3f), planar %.3f\n", f.n_points,
              f.n_valid, f.edge_ratio(), edge_precision, f.planar_ratio());
  EXPECT_GT(f.edge_ratio(), 0.01);     // a structured scene is well above the 1% of the paper
  EXPECT_GE(edge_precision, 0.95);     // noise does not read as edges
  EXPECT_GT(f.planar_ratio(), 0.6);
  EXPECT_LT(planar_on_edge, 0.01 * f.planar_indices.size());
  for (std::size_t i = 0; i < f.type.size(); ++i) {
    if (f.type[i] == FeatureType::kEdge) {
      EXPECT_GT(f.smoothness[i], 0.5f);
    } else if (f.type[i] == FeatureType::kPlanar) {
      EXPECT_LT(f.smoothness[i], 0.25f);
    }
  }
}

TEST(LidarFeatures, TunnelHasAlmostNoEdges) {
  std::mt19937_64 rng(4);
  test::Scene tube;
  tube.ground_z.reset();
  tube.tunnel_radius = 4.0;
  tube.tunnel_z = 0.7;
  const sensors::LidarScan scan =
      test::vlp16_scan(tube, [](double) { return pose_at(0.7); }, 0.0, 0.03, rng);
  const LidarFeatures f = extract_features(scan.points, {});
  std::printf("tunnel: edge %.4f planar %.3f\n", f.edge_ratio(), f.planar_ratio());
  EXPECT_LT(f.edge_ratio(), 0.002);
  EXPECT_GT(f.planar_ratio(), 0.8);  // smooth surface: most points are planar
}

TEST(LidarFeatures, RandomRangesHaveAlmostNoFeatures) {
  // Smoke-like returns: every beam ends at a random range between 1 and 8 m.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> r(1.0, 8.0);
  std::vector<sensors::LidarPoint> pts;
  for (int k = 0; k < 1808; ++k)
    for (int l = 0; l < 16; ++l) {
      const double az = 2 * M_PI * k / 1808, el = test::vlp16_elevation_deg(l) * test::kDeg, d = r(rng);
      sensors::LidarPoint p;
      p.x = float(d * std::cos(el) * std::cos(az));
      p.y = float(d * std::cos(el) * std::sin(az));
      p.z = float(d * std::sin(el));
      p.ring = static_cast<std::uint16_t>((test::vlp16_elevation_deg(l) + 15) / 2);
      pts.push_back(p);
    }
  const LidarFeatures f = extract_features(pts, {});
  std::printf("random ranges: valid %.4f edge %.4f planar %.4f\n", double(f.n_valid) / f.n_points,
              f.edge_ratio(), f.planar_ratio());
  EXPECT_LT(f.feature_ratio(), 0.002);
}

TEST(LidarFeatures, GapsBreakTheWindows) {
  // A plane seen with a missing block of returns: points next to the gap get no window, the
  // others stay planar; no edge appears at the gap.
  std::mt19937_64 rng(6);
  test::Scene wall;
  wall.ground_z.reset();
  wall.boxes.push_back(test::static_box({10, -50, -50}, {11, 50, 50}, 1));
  sensors::LidarScan scan = test::vlp16_scan(wall, [](double) { return pose_at(0.0); }, 0.0, 0.01, rng);
  std::vector<sensors::LidarPoint> holed;
  for (const auto& p : scan.points) {
    const double az = std::atan2(p.y, p.x) / test::kDeg;
    if (az < 10.0 || az > 12.0) holed.push_back(p);
  }
  const LidarFeatures f = extract_features(holed, {});
  EXPECT_EQ(f.edge_indices.size(), 0u);
  EXPECT_GT(f.planar_ratio(), 0.8);
  EXPECT_EQ(extract_features({}, {}).n_points, 0u);
  LidarFeatureConfig bad;
  bad.edge_threshold = 0.1;
  bad.planar_threshold = 0.2;
  EXPECT_THROW(extract_features(holed, bad), std::invalid_argument);
}

}  // namespace
}  // namespace afrlio::fusion
