// Unit tests of the odometry front end's own pieces: the degradation detector's tests and
// hysteresis, the radar scan-to-submap model (Jacobian against the generic tester, convergence on
// a synthetic map), and the IMU history's trajectories.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "fusion/degradation_detector.hpp"
#include "fusion/ieskf.hpp"
#include "fusion/jacobian_check.hpp"
#include "fusion/odometry.hpp"
#include "fusion/odometry_imu_history.hpp"
#include "fusion/odometry_lidar_model.hpp"
#include "fusion/submap_radar_model.hpp"
#include "fusion/voxel_map.hpp"
#include "sensors/rng.hpp"

namespace afrlio::fusion {
namespace {

DegradationEvidence healthy() {
  DegradationEvidence e;
  e.points = 3000;
  e.near_ratio = 0.01;
  e.feature_ratio = 0.4;
  e.match_ratio = 0.8;
  e.min_normalized_eigenvalue = 0.2;
  return e;
}

TEST(DegradationDetector, EachTestAloneDegradesAFrame) {
  const DegradationDetector d;
  EXPECT_FALSE(d.assess(healthy()).frame_degraded);
  EXPECT_LT(d.assess(healthy()).score, 0.5);
  auto few = healthy();
  few.points = 100;
  auto shell = healthy();
  shell.near_ratio = 0.6;
  auto featureless = healthy();
  featureless.feature_ratio = 0.005;

  auto tunnel = healthy();
  tunnel.min_normalized_eigenvalue = 0.001;
  for (const auto& e : {few, shell, featureless, tunnel}) {
    const auto v = d.assess(e);
    EXPECT_TRUE(v.frame_degraded);
    EXPECT_GT(v.score, 0.5);
    EXPECT_LE(v.score, 1.0);
  }
}

TEST(DegradationDetector, HysteresisInBothDirections) {
  DegradationConfig c;
  c.frames_to_degrade = 3;
  c.frames_to_recover = 10;
  DegradationDetector d(c);
  auto bad = healthy();
  bad.min_normalized_eigenvalue = 0.0;
  // Isolated degraded frames never switch (no chattering).
  for (int i = 0; i < 50; ++i) {
    const auto v = d.update(i % 3 == 2 ? bad : healthy());
    EXPECT_FALSE(v.degraded);
    EXPECT_FALSE(v.changed);
  }
  // Three consecutive degraded frames do.
  EXPECT_FALSE(d.update(bad).degraded);
  EXPECT_FALSE(d.update(bad).degraded);
  const auto third = d.update(bad);
  EXPECT_TRUE(third.degraded);
  EXPECT_TRUE(third.changed);
  // Recovery needs ten healthy frames in a row; a degraded one restarts the count.
  for (int i = 0; i < 9; ++i) EXPECT_TRUE(d.update(healthy()).degraded);
  EXPECT_TRUE(d.update(bad).degraded);
  for (int i = 0; i < 9; ++i) EXPECT_TRUE(d.update(healthy()).degraded);
  const auto back = d.update(healthy());
  EXPECT_FALSE(back.degraded);
  EXPECT_TRUE(back.changed);
}

TEST(DegradationDetector, RejectsBadConfig) {
  DegradationConfig c;
  c.frames_to_recover = 0;
  EXPECT_THROW(DegradationDetector{c}, std::invalid_argument);
}

TEST(DegradationDetector, NormalizedEigenvalueSeesTheUnconstrainedAxis) {
  // A tunnel: normals along y and z only.
  Eigen::Matrix<double, 6, 6> info = Eigen::Matrix<double, 6, 6>::Zero();
  info(4, 4) = 50.0;
  info(5, 5) = 100.0;
  EXPECT_NEAR(min_normalized_translation_eigenvalue(info), 0.0, 1e-12);
  info(3, 3) = 50.0;  // a wall facing x as well
  EXPECT_NEAR(min_normalized_translation_eigenvalue(info), 0.25, 1e-12);
  info(3, 3) = std::nan("");
  EXPECT_EQ(min_normalized_translation_eigenvalue(info), 0.0);
}

NavState some_state() {
  NavState x;
  x.R_world_body = so3::exp(Eigen::Vector3d(0.05, -0.1, 0.8));
  x.p_world_body = Eigen::Vector3d(3.0, -2.0, 0.5);
  return x;
}

TEST(RadarSubmapModel, JacobianMatchesNumerical) {
  const NavState x = some_state();
  const Eigen::Vector3d p_body(12.0, -3.0, 1.5), mu(10.0, 4.0, 2.0);
  Eigen::Matrix<double, 3, 6> J;
  RadarSubmapModel::residual(x, p_body, mu, &J);
  Eigen::MatrixXd J18 = Eigen::MatrixXd::Zero(3, kStateDim);
  J18.leftCols<6>() = J;
  auto f = [&](const NavState& y) { return Eigen::Vector3d(RadarSubmapModel::residual(y, p_body, mu)); };
  const auto c = check_jacobian(f, x, J18);
  EXPECT_TRUE(c.ok) << "worst ratio " << c.worst_ratio << " at " << c.worst_row << "," << c.worst_col;
}

// One VLP-16-like ring (elevation `elevation_deg`, 0.2 deg azimuth steps) from a sensor at
// `origin` on a building whose corner faces it at (c, c): the faces x = c (y >= c) and
// y = c (x >= c).
std::vector<Eigen::Vector3d> corner_ring(const Eigen::Vector3d& origin, double elevation_deg, double c = 30.0) {
  std::vector<Eigen::Vector3d> pts;
  const double e = elevation_deg * 3.14159265358979 / 180.0;
  for (double az = 40.0; az <= 50.0; az += 0.2) {
    const double a = az * 3.14159265358979 / 180.0;
    const Eigen::Vector3d u(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    const double r_x = (c - origin.x()) / u.x(), r_y = (c - origin.y()) / u.y();
    const Eigen::Vector3d hx = origin + r_x * u, hy = origin + r_y * u;
    pts.push_back(hx.y() >= c ? hx : hy);  // the face the ray meets first
  }
  return pts;
}

int matches_of_one_point(const VoxelMap& map, const Eigen::Vector3d& p_world, const Eigen::Vector3d& sensor,
                         double min_elevation_spread) {
  PointToPlaneConfig c;
  c.neighbours = 8;
  c.min_elevation_spread = min_elevation_spread;
  // Planarity 0.2: a corner's polyline is an L, l_mid / l_max = 0.25 when its arms are equal;
  // with map noise and five neighbours such patches passed 0.3 in the scenes (0.2-0.8 measured).
  LidarPlaneModel model(map, c, 0.2);
  const std::vector<Eigen::Vector3d> scan{p_world - sensor};
  model.set_scan(scan, Eigen::Isometry3d::Identity());
  NavState x;
  x.p_world_body = sensor;
  NormalEquations eq;
  model.linearize(x, 0, eq);
  return model.matched();
}

TEST(LidarPlaneModel, RejectsOneRingSeenEdgeOn) {
  // The map holds one ring round the corner seen from 4 m back; the sensor now sees the corner on
  // the same ring. The ring's points bend round the corner (two directions) with a vertical
  // normal: a plane to the two-direction test, one scan line in truth.
  VoxelMap map(VoxelMapConfig{0.2});
  const Eigen::Vector3d then(-4.0, 0.0, 0.7), now(0.0, 0.0, 0.7);
  map.insert(corner_ring(then, 3.0));
  const Eigen::Vector3d p = corner_ring(now, 3.0)[25];  // near the corner
  EXPECT_EQ(matches_of_one_point(map, p, now, 0.0), 1) << "the polyline must pass the planarity test";
  EXPECT_EQ(matches_of_one_point(map, p, now, 3.14159265358979 / 180.0), 0);
}

TEST(LidarPlaneModel, ElevationSpreadOfNeighbours) {
  // Neighbours at 12 and 15 deg of elevation, 40 m away, seen from a sensor at (1, 2, 0.7).
  const Eigen::Vector3d sensor(1.0, 2.0, 0.7);
  Neighbours nb;
  nb.count = 0;
  for (const double e_deg : {12.0, 13.5, 15.0}) {
    const double e = e_deg * 3.14159265358979 / 180.0;
    nb.points[nb.count++] = (sensor + 40.0 * Eigen::Vector3d(std::cos(e) * 0.6, std::cos(e) * 0.8, std::sin(e))).cast<float>();
  }
  Eigen::Isometry3d T_sensor_world = Eigen::Isometry3d::Identity();
  T_sensor_world.translation() = -sensor;
  EXPECT_NEAR(LidarPlaneModel::elevation_spread(nb, T_sensor_world) * 180.0 / 3.14159265358979, 3.0, 0.01);
}

// The association's early-out form of the test gives the full spread's verdict on every
// neighbourhood, at thresholds around the spread itself (ulps either side) and far from it.
TEST(LidarPlaneModel, SpansElevationIsTheSpreadTest) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d T_sensor_world = Eigen::Isometry3d::Identity();
  T_sensor_world.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 0.1, 1.0).normalized()).toRotationMatrix();
  T_sensor_world.translation() = Eigen::Vector3d(-3.0, 1.0, -0.7);
  int spanning = 0;  // both verdicts are exercised
  for (int trial = 0; trial < 4000; ++trial) {
    Neighbours nb;
    nb.count = trial % 9;
    const Eigen::Vector3d centre(30.0 * u(gen), 30.0 * u(gen), 3.0 * u(gen));
    const double size = trial % 3 == 0 ? 0.05 : 1.0;
    for (int k = 0; k < nb.count; ++k) nb.points[k] = (centre + size * Eigen::Vector3d(u(gen), u(gen), u(gen))).cast<float>();
    const double spread = LidarPlaneModel::elevation_spread(nb, T_sensor_world);
    for (const double t : {spread, std::nextafter(spread, 0.0), std::nextafter(spread, 1.0), 0.5 * spread, 2.0 * spread,
                           std::numbers::pi / 180.0}) {
      ASSERT_EQ(LidarPlaneModel::spans_elevation(nb, T_sensor_world, t), spread >= t) << "trial " << trial << " t " << t;
    }
    spanning += LidarPlaneModel::spans_elevation(nb, T_sensor_world, 0.25 * spread);
  }
  EXPECT_GT(spanning, 500);
}

TEST(LidarPlaneModel, KeepsAWallSeenAlongSeveralRings) {
  // Three rings 2 deg apart on a near face (y = 8, 0.4 m between rings): a surface patch, kept.
  VoxelMap map(VoxelMapConfig{0.2});
  const Eigen::Vector3d then(-1.0, 0.0, 0.7), now(0.0, 0.0, 0.7);
  for (const double e : {1.0, 3.0, 5.0}) map.insert(corner_ring(then, e, 8.0));
  const Eigen::Vector3d p = corner_ring(now, 3.0, 8.0)[3];  // on the face y = 8, away from the corner
  ASSERT_NEAR(p.y(), 8.0, 1e-9);
  EXPECT_EQ(matches_of_one_point(map, p, now, 3.14159265358979 / 180.0), 1);
}

// A radar-like map: sparse noisy points on three walls and the ground around the origin.
std::vector<Eigen::Vector3d> walls(sensors::Rng& rng, double noise) {
  std::normal_distribution<double> n(0.0, noise);
  std::uniform_real_distribution<double> u(-20.0, 20.0), h(0.0, 4.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 1500; ++i) {
    pts.emplace_back(u(rng), 8.0 + n(rng), h(rng));    // wall y = 8
    pts.emplace_back(u(rng), -9.0 + n(rng), h(rng));   // wall y = -9
    pts.emplace_back(15.0 + n(rng), u(rng) * 0.4, h(rng));  // wall x = 15
  }
  return pts;
}

TEST(RadarSubmapModel, IteratedUpdateRecoversAnOffset) {
  sensors::Rng rng(7);
  VoxelMap map(VoxelMapConfig{1.0, 2, 150.0, 10.0});
  map.insert(walls(rng, 0.05));
  // The scan: other samples of the same walls, seen from the true pose (identity).
  std::vector<Eigen::Vector3d> scan = walls(rng, 0.05);
  scan.resize(600);
  const Eigen::Isometry3d T_body_radar = Eigen::Isometry3d::Identity();
  RadarSubmapModel model(map);
  model.set_scan(scan, T_body_radar);
  NavState x0;
  x0.p_world_body = Eigen::Vector3d(0.3, -0.25, 0.0);
  StateMatrix P = StateMatrix::Identity() * 1e-4;
  P.block<3, 3>(StateIndex::kPos, StateIndex::kPos) = Eigen::Matrix3d::Identity() * 1.0;
  P.block<3, 3>(StateIndex::kRot, StateIndex::kRot) = Eigen::Matrix3d::Identity() * 1e-3;
  IteratedUpdateConfig uc;
  uc.max_iterations = 10;
  Ieskf filter(x0, P, ImuNoise{}, uc);
  const UpdateReport r = filter.update(model);
  EXPECT_TRUE(r.applied);
  EXPECT_GT(model.matched(), 100);
  EXPECT_LT(filter.state().p_world_body.head<2>().norm(), 0.08) << filter.state().p_world_body.transpose();
}

TEST(ImuHistory, TrajectoryFollowsTheRecordedMotion) {
  // Constant velocity 2 m/s along x, level, no rotation: the IMU measures only -g.
  ImuHistory h(1.0);
  NavState x;
  x.v_world_body = Eigen::Vector3d(2.0, 0.0, 0.0);
  for (int k = 0; k <= 200; ++k) {
    sensors::ImuSample s;
    s.t = 0.005 * k;
    s.accel = Eigen::Vector3d(0.0, 0.0, 9.81);
    x.p_world_body = Eigen::Vector3d(2.0 * s.t, 0.0, 0.0);
    h.push(s, x);
  }
  PoseTrajectory traj;
  ASSERT_TRUE(h.trajectory(0.8, 0.9, 0.2, traj));
  EXPECT_NEAR(traj.T_world_body(0.85).translation().x(), 1.7, 1e-9);
  EXPECT_NEAR(traj.T_world_body(0.95).translation().x(), 1.9, 1e-9);  // extrapolated
}

TEST(Odometry, RejectsBadConfig) {
  EXPECT_NO_THROW(Odometry(OdometryConfig{}, Extrinsics{}));
  OdometryConfig c;
  c.lidar_subspace_max_age = -0.1;
  EXPECT_THROW(Odometry(c, Extrinsics{}), std::invalid_argument);
  c = OdometryConfig{};
  c.lidar_subspace_min_eigenvalue = std::nan("");
  EXPECT_THROW(Odometry(c, Extrinsics{}), std::invalid_argument);
  c = OdometryConfig{};
  c.degeneracy_stride = 0;
  EXPECT_THROW(Odometry(c, Extrinsics{}), std::invalid_argument);
}

}  // namespace
}  // namespace afrlio::fusion
