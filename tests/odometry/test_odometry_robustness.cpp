// Robustness (issue 6, item 9): a LiDAR blackout (empty scans), a radar dropout, an IMU gap,
// out-of-order and duplicate stamps, NaN points. Every method keeps going, counts what it rejected
// and never emits NaN; the estimate stays close to the truth.
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include <gtest/gtest.h>

#include "odometry_harness.hpp"
#include "sim/trajectory.hpp"
#include "sim/world.hpp"

namespace afrlio::odometry_test {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

struct Outcome {
  fusion::Method method;
  fusion::OdometryCounters counters;
  std::size_t estimates = 0, non_finite = 0, bad_masks = 0;
  double final_error = 0.0;  // after aligning the first estimate with the truth
  int injected_imu = 0, injected_lidar = 0, injected_radar = 0, injected_nan = 0;
};

bool finite(const fusion::FrameEstimate& e) {
  return e.T_world_body.matrix().allFinite() && e.v_world.allFinite() && e.pose_cov.allFinite();
}

std::vector<Outcome> run_perturbed() {
  Scene scene = clear_scene();
  scene.duration = 16.0;
  const sim::World world(scene.world);
  const sim::Trajectory truth(scene.trajectory);
  sim::Bridge bridge(world, truth, scene.sensors, scene.seed, scene.duration);
  const fusion::Extrinsics ext{bridge.rig().T_body_lidar, bridge.rig().T_body_radar};
  const fusion::Method methods[] = {fusion::Method::kLio, fusion::Method::kRio, fusion::Method::kLrio,
                                    fusion::Method::kAfrlio};
  std::vector<std::unique_ptr<fusion::Odometry>> odo;
  std::vector<Outcome> out;
  for (auto m : methods) {
    fusion::OdometryConfig c;
    c.method = m;
    odo.push_back(std::make_unique<fusion::Odometry>(c, ext));
    out.push_back(Outcome{m, {}});
  }
  std::vector<Eigen::Isometry3d> first_est(odo.size()), first_true(odo.size());
  std::vector<bool> have_first(odo.size(), false);
  sim::SensorEvent e;
  sensors::ImuSample previous_imu;
  sensors::LidarScan previous_scan;
  sensors::RadarScan previous_radar;
  int imu_count = 0, lidar_count = 0, radar_count = 0;
  fusion::LidarFrameReport lrep;
  fusion::RadarFrameReport rrep;

  auto record = [&](std::size_t k, const std::optional<fusion::FrameEstimate>& est) {
    if (!est) return;
    Outcome& o = out[k];
    ++o.estimates;
    if (!finite(*est)) {
      ++o.non_finite;
      return;
    }
    const Eigen::Isometry3d T_true = truth.at(est->t).T_world_body();
    if (!have_first[k]) {
      first_est[k] = est->T_world_body;
      first_true[k] = T_true;
      have_first[k] = true;
    }
    const Eigen::Isometry3d T0 = first_true[k] * first_est[k].inverse();
    o.final_error = ((T0 * est->T_world_body).translation() - T_true.translation()).norm();
  };

  while (bridge.next(e)) {
    const double t = e.t;
    for (std::size_t k = 0; k < odo.size(); ++k) {
      fusion::Odometry& o = *odo[k];
      Outcome& oc = out[k];
      switch (e.kind) {
        case sim::SensorKind::kImu: {
          if (t > 5.0 && t < 5.1) break;  // an IMU gap of 0.1 s (20 samples)
          o.add_imu(e.imu);
          if (imu_count % 97 == 50) {  // duplicate and out-of-order stamps
            o.add_imu(e.imu);
            o.add_imu(previous_imu);
            if (k == 0) oc.injected_imu += 2;
          }
          break;
        }
        case sim::SensorKind::kLidar: {
          sensors::LidarScan scan = e.lidar;
          if (t > 7.0 && t < 8.5) scan.points.clear();  // blackout: empty scans
          if (lidar_count % 10 == 3 && !scan.points.empty()) {
            for (std::size_t i = 0; i < scan.points.size(); i += 50) scan.points[i].x = kNaN;
            if (k == 0) oc.injected_nan += static_cast<int>((scan.points.size() + 49) / 50);
          }
          const auto est = o.add_lidar(scan, &lrep);
          if (est && lrep.removed.size() != scan.points.size()) ++oc.bad_masks;
          record(k, est);
          if (lidar_count % 25 == 12) {  // the same scan again: rejected
            EXPECT_FALSE(o.add_lidar(scan).has_value());
            if (k == 0) ++oc.injected_lidar;
          }
          break;
        }
        case sim::SensorKind::kRadar: {
          if (t > 10.0 && t < 11.5) break;  // radar dropout
          sensors::RadarScan radar = e.radar;
          if (radar_count % 7 == 2 && !radar.points.empty()) {
            radar.points[0].doppler = kNaN;
            if (k == 0) ++oc.injected_nan;
          }
          const auto est = o.add_radar(radar, &rrep);
          if (est && rrep.point_class.size() != radar.points.size()) ++oc.bad_masks;
          record(k, est);
          if (radar_count % 20 == 5) {
            EXPECT_FALSE(o.add_radar(previous_radar).has_value());  // stale
            if (k == 0) ++oc.injected_radar;
          }
          break;
        }
        case sim::SensorKind::kGnss: break;
      }
    }
    if (e.kind == sim::SensorKind::kImu) previous_imu = e.imu, ++imu_count;
    if (e.kind == sim::SensorKind::kLidar) previous_scan = e.lidar, ++lidar_count;
    if (e.kind == sim::SensorKind::kRadar) previous_radar = e.radar, ++radar_count;
  }
  for (std::size_t k = 0; k < odo.size(); ++k) {
    out[k].counters = odo[k]->counters();
    out[k].injected_imu = out[0].injected_imu;
    out[k].injected_lidar = out[0].injected_lidar;
    out[k].injected_radar = out[0].injected_radar;
    out[k].injected_nan = out[0].injected_nan;
  }
  return out;
}

const std::vector<Outcome>& outcomes() {
  static const std::vector<Outcome> o = run_perturbed();
  return o;
}

TEST(OdometryRobustness, KeepsGoingAndNeverEmitsNaN) {
  for (const auto& o : outcomes()) {
    const auto& c = o.counters;
    std::printf("[robustness] %-6s estimates %zu non-finite %zu final error %.3f m | imu rejected %llu gaps %llu "
                "lidar rejected %llu empty %llu radar rejected %llu empty %llu nan %llu errors %llu/%llu resets %llu\n",
                method_name(o.method), o.estimates, o.non_finite, o.final_error,
                (unsigned long long)c.imu_rejected, (unsigned long long)c.imu_gaps,
                (unsigned long long)c.lidar_rejected, (unsigned long long)c.lidar_empty,
                (unsigned long long)c.radar_rejected, (unsigned long long)c.radar_empty,
                (unsigned long long)c.nan_points, (unsigned long long)c.lidar_errors,
                (unsigned long long)c.radar_errors, (unsigned long long)c.filter_resets);
    EXPECT_EQ(o.non_finite, 0u) << method_name(o.method);
    EXPECT_EQ(o.bad_masks, 0u) << method_name(o.method);
    EXPECT_GT(o.estimates, 200u) << method_name(o.method);
    EXPECT_LT(o.final_error, 1.0) << method_name(o.method);
  }
}

TEST(OdometryRobustness, CountsWhatItRejected) {
  for (const auto& o : outcomes()) {
    const auto& c = o.counters;
    EXPECT_GE(c.imu_rejected, static_cast<std::uint64_t>(o.injected_imu)) << method_name(o.method);
    EXPECT_GE(c.imu_gaps, 1u) << method_name(o.method);
    EXPECT_GE(c.lidar_rejected, static_cast<std::uint64_t>(o.injected_lidar)) << method_name(o.method);
    EXPECT_GE(c.radar_rejected, static_cast<std::uint64_t>(o.injected_radar)) << method_name(o.method);
    EXPECT_GE(c.lidar_empty, 14u) << method_name(o.method);
    EXPECT_EQ(c.lidar_errors + c.radar_errors, 0u) << method_name(o.method);
    if (o.method != fusion::Method::kRio) {
      // NaN LiDAR points are counted by every method that reads the LiDAR.
      EXPECT_GE(c.nan_points, 100u) << method_name(o.method);
    }
  }
}

TEST(OdometryRobustness, AfrlioRidesOutTheBlackoutOnRadar) {
  for (const auto& o : outcomes()) {
    if (o.method == fusion::Method::kAfrlio) {
      EXPECT_GE(o.counters.switches, 2u);
    }
  }
}

// Determinism: the same inputs give the same outputs bit for bit (every method, two runs).
TEST(OdometryDeterminism, SameInputsSameOutputsBitForBit) {
  Scene scene = clear_scene();
  scene.duration = 8.0;
  RunOptions o;
  o.methods = {fusion::Method::kLio, fusion::Method::kRio, fusion::Method::kLrio, fusion::Method::kAfrlio};
  const auto a = run_scene(scene, o);
  const auto b = run_scene(scene, o);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].frames.size(), b[k].frames.size()) << method_name(a[k].method);
    ASSERT_GT(a[k].frames.size(), 50u);
    for (std::size_t i = 0; i < a[k].frames.size(); ++i) {
      const Eigen::Matrix4d& A = a[k].frames[i].T_est.matrix();
      const Eigen::Matrix4d& B = b[k].frames[i].T_est.matrix();
      ASSERT_EQ(std::memcmp(A.data(), B.data(), sizeof(double) * 16), 0)
          << method_name(a[k].method) << " at t = " << a[k].frames[i].t;
    }
  }
}

}  // namespace
}  // namespace afrlio::odometry_test
