// LiDAR motion compensation and radar-to-LiDAR time alignment: a VLP-16 scan of a known scene
// cast from the pose at every firing must deskew to the scene as seen from the scan-end pose.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "fusion/deskew.hpp"
#include "motions.hpp"
#include "synthetic.hpp"

namespace afrlio::fusion {
namespace {

using test::Motion;

test::Scene room() {
  test::Scene s;
  s.ground_z = 0.0;
  s.boxes.push_back(test::static_box(Eigen::Vector3d(-20, -15, 0), Eigen::Vector3d(30, -14, 6), 1));
  s.boxes.push_back(test::static_box(Eigen::Vector3d(-20, 14, 0), Eigen::Vector3d(30, 15, 6), 2));
  s.boxes.push_back(test::static_box(Eigen::Vector3d(-21, -15, 0), Eigen::Vector3d(-20, 15, 6), 3));
  s.boxes.push_back(test::static_box(Eigen::Vector3d(30, -15, 0), Eigen::Vector3d(31, 15, 6), 4));
  for (int k = 0; k < 6; ++k) s.boxes.push_back(test::static_box(Eigen::Vector3d(-10.0 + 6 * k, 5, 0), Eigen::Vector3d(-9.0 + 6 * k, 6, 3), 10 + k));
  return s;
}

Eigen::Isometry3d lidar_mount() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()).toRotationMatrix() *
               Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.1, -0.05, 0.4);
  return T;
}

struct Case {
  sensors::LidarScan scan;
  test::ScanTruth truth;
};

Case make_scan(const Motion& m, double t_start) {
  std::mt19937_64 rng(1);
  const Eigen::Isometry3d T_bl = lidar_mount();
  Case c;
  c.scan = test::vlp16_scan(
      room(), [&](double t) { return test::T_world_body(m, t) * T_bl; }, t_start, 0.0, rng, &c.truth);
  return c;
}

// Largest distance between deskewed points and the true scene seen from the scan-end LiDAR pose.
double max_error(const Case& c, const std::vector<sensors::LidarPoint>& out, const Motion& m) {
  const Eigen::Isometry3d T_end = test::T_world_body(m, c.scan.t_end) * lidar_mount();
  double worst = 0.0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Eigen::Vector3d want = T_end.inverse() * c.truth.world[i];
    worst = std::max(worst, (Eigen::Vector3d(out[i].x, out[i].y, out[i].z) - want).norm());
  }
  return worst;
}

// Largest distance between the same points of two deskewed scans.
double max_difference(const std::vector<sensors::LidarPoint>& a, const std::vector<sensors::LidarPoint>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
    worst = std::max(worst, double((Eigen::Vector3f(a[i].x, a[i].y, a[i].z) -
                                    Eigen::Vector3f(b[i].x, b[i].y, b[i].z)).norm()));
  return worst;
}

TEST(Deskew, ExactPosesGiveTheSceneAtScanEnd) {
  const Motion m = test::circle(6.0, 3.0);  // 3 m/s, 0.5 rad/s
  const Case c = make_scan(m, 1.0);
  ASSERT_GT(c.scan.points.size(), 20000u);
  std::vector<sensors::LidarPoint> out;
  deskew_scan(c.scan, [&](double t) { return test::T_world_body(m, t); }, lidar_mount(), out);
  ASSERT_EQ(out.size(), c.scan.points.size());
  const double err = max_error(c, out, m);
  // Raw points (no compensation) are off by the motion over the sweep.
  const double raw = max_error(c, c.scan.points, m);
  std::printf("deskew max error %.2e m (raw scan %.3f m)\n", err, raw);
  EXPECT_LT(err, 2e-4);  // float storage of points up to ~40 m
  EXPECT_GT(raw, 0.3);
  EXPECT_EQ(out[123].ring, c.scan.points[123].ring);
  EXPECT_EQ(out[123].time, c.scan.points[123].time);
}

TEST(Deskew, ImuTrajectoryMatchesExactPoses) {
  for (const bool general : {false, true}) {
    const Motion m = general ? test::wobble() : test::circle(6.0, 3.0);
    const Case c = make_scan(m, 1.0);
    // IMU at 200 Hz from before the scan; the filter state at the scan start.
    const auto imu = test::imu_samples(m, 0.9, 1.15, 200.0);
    const PoseTrajectory traj = PoseTrajectory::from_imu(test::state_at(m, 1.0), imu, c.scan.t_end);
    std::vector<sensors::LidarPoint> fast, generic;
    deskew_scan(c.scan, traj, lidar_mount(), fast);
    deskew_scan(c.scan, PoseAtTime(traj), lidar_mount(), generic);
    const double diff = max_difference(fast, generic);
    const double err = max_error(c, fast, m);
    std::printf("%s motion: IMU deskew max error %.2e m, fast vs generic %.1e m\n",
                general ? "general" : "circle", err, diff);
    EXPECT_LT(diff, 8e-6);  // interpolated between exact maps 50 us apart: about a float step at 40 m
    EXPECT_LT(err, general ? 2e-3 : 2e-4);
  }
}

// The front end deskews its scan buffer in place: the same points to the bit as into a copy.
TEST(Deskew, InPlaceEqualsTheCopy) {
  const Motion m = test::wobble();
  const Case c = make_scan(m, 1.0);
  const auto imu = test::imu_samples(m, 0.9, 1.15, 200.0);
  const PoseTrajectory traj = PoseTrajectory::from_imu(test::state_at(m, 1.0), imu, c.scan.t_end);
  std::vector<sensors::LidarPoint> copy;
  deskew_scan(c.scan, traj, lidar_mount(), copy);
  sensors::LidarScan in_place = c.scan;
  in_place.points[5].x = std::numeric_limits<float>::quiet_NaN();  // passes through either way
  copy[5].x = in_place.points[5].x;
  deskew_scan(in_place, traj, lidar_mount());
  ASSERT_EQ(in_place.points.size(), copy.size());
  EXPECT_GT(max_difference(in_place.points, c.scan.points), 0.01);  // it did move them
  for (std::size_t i = 0; i < copy.size(); ++i) {
    if (i == 5) {
      EXPECT_TRUE(std::isnan(in_place.points[i].x));
      continue;
    }
    ASSERT_EQ(in_place.points[i].x, copy[i].x) << i;
    ASSERT_EQ(in_place.points[i].y, copy[i].y) << i;
    ASSERT_EQ(in_place.points[i].z, copy[i].z) << i;
    ASSERT_EQ(in_place.points[i].time, copy[i].time) << i;
  }
  EXPECT_THROW(deskew_scan(in_place, PoseTrajectory{}, lidar_mount()), std::invalid_argument);
}

// A sweep longer than the interpolation's 65536 nodes at 50 us (3.3 s) spaces them wider; the
// result must still match the per-point deskew of the same trajectory.
TEST(Deskew, LongSweepMatchesThePerPointPath) {
  const Motion m = test::wobble();
  Case c = make_scan(m, 1.0);
  const double stretch = 50.0;  // a 5 s sweep
  for (auto& p : c.scan.points) p.time *= static_cast<float>(stretch);
  c.scan.t_end = c.scan.t_start + stretch * (c.scan.t_end - c.scan.t_start);
  const auto imu = test::imu_samples(m, 0.9, c.scan.t_end + 0.1, 200.0);
  const PoseTrajectory traj = PoseTrajectory::from_imu(test::state_at(m, 1.0), imu, c.scan.t_end);
  std::vector<sensors::LidarPoint> fast, generic;
  deskew_scan(c.scan, traj, lidar_mount(), fast);
  deskew_scan(c.scan, PoseAtTime(traj), lidar_mount(), generic);
  ASSERT_EQ(fast.size(), generic.size());
  const double diff = max_difference(fast, generic);
  std::printf("5 s sweep: fast vs generic %.1e m\n", diff);
  EXPECT_LT(diff, 8e-6);
}

TEST(Deskew, RadarFrameGoesToTheLidarTimeInTheRightDirection) {
  const Motion m = test::circle(6.0, 3.0);
  Eigen::Isometry3d T_body_radar = Eigen::Isometry3d::Identity();
  T_body_radar.translation() = Eigen::Vector3d(0.3, 0.0, 0.3);
  const Eigen::Isometry3d T_body_lidar = lidar_mount();
  const double t_radar = 1.03, t_lidar = 1.1;
  const PoseAtTime pose = [&](double t) { return test::T_world_body(m, t); };
  const Eigen::Isometry3d T_lr = T_lidar_radar(pose, t_radar, t_lidar, T_body_radar, T_body_lidar);
  // A static world point seen by the radar at t_radar must land where the LiDAR sees it at t_lidar.
  const Eigen::Vector3d p_world(8.0, 3.0, 1.2);
  const Eigen::Vector3d p_radar = (pose(t_radar) * T_body_radar).inverse() * p_world;
  const Eigen::Vector3d want = (pose(t_lidar) * T_body_lidar).inverse() * p_world;
  EXPECT_LT((T_lr * p_radar - want).norm(), 1e-12);
  // The inverse delta (the released code's direction) misses by twice the motion in between.
  const Eigen::Isometry3d delta = pose(t_lidar).inverse() * pose(t_radar);
  const Eigen::Isometry3d inverted = T_body_lidar.inverse() * delta.inverse() * T_body_radar;
  EXPECT_GT((inverted * p_radar - want).norm(), 0.3);

  // Radial motion of a target: after dt it has moved by u * radial_speed * dt.
  sensors::RadarScan radar;
  radar.t = t_radar;
  const Eigen::Vector3d x(10.0, 2.0, 0.5);
  radar.points.push_back({float(x.x()), float(x.y()), float(x.z()), 0.f, 10.f});
  const std::vector<int> idx = {0}, cluster = {4};
  const std::vector<double> speed = {-2.0};  // closing in at 2 m/s
  const auto aligned = align_radar_points(radar, idx, cluster, speed, T_lr, t_lidar - t_radar);
  ASSERT_EQ(aligned.size(), 1u);
  const Eigen::Vector3d moved = x.cast<float>().cast<double>() * (1.0 - 2.0 * 0.07 / x.norm());
  EXPECT_LT((aligned[0].p_lidar - T_lr * moved).norm(), 1e-5);
  EXPECT_EQ(aligned[0].cluster, 4);
  const auto still = align_radar_points(radar, idx, cluster, speed, T_lr, 0.0);
  EXPECT_LT((still[0].p_lidar - T_lr * x.cast<float>().cast<double>()).norm(), 1e-9);
}

TEST(Deskew, OutOfRangeAndBadInput) {
  const Motion m = test::circle(6.0, 3.0);
  const Case c = make_scan(m, 1.0);
  const auto imu = test::imu_samples(m, 0.9, 1.05, 200.0);
  // The trajectory ends at 1.05, the scan at about 1.1: within the extrapolation allowance...
  const PoseTrajectory traj = PoseTrajectory::from_imu(test::state_at(m, 1.0), imu, 1.05, 0.01);
  std::vector<sensors::LidarPoint> out;
  EXPECT_THROW(deskew_scan(c.scan, traj, lidar_mount(), out), std::invalid_argument);
  EXPECT_THROW(deskew_scan(c.scan, PoseTrajectory{}, lidar_mount(), out), std::invalid_argument);
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = NAN;
  const PoseTrajectory ok = PoseTrajectory::from_imu(test::state_at(m, 1.0), imu, 1.2);
  EXPECT_THROW(deskew_scan(c.scan, ok, bad, out), std::invalid_argument);
  // A non-finite point passes through, the rest are deskewed.
  sensors::LidarScan s = c.scan;
  s.points[5].x = NAN;
  deskew_scan(s, ok, lidar_mount(), out);
  EXPECT_TRUE(std::isnan(out[5].x));
  EXPECT_TRUE(std::isfinite(out[6].x));
  sensors::LidarScan empty;
  deskew_scan(empty, ok, lidar_mount(), out);
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace afrlio::fusion
