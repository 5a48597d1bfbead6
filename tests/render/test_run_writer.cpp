// The reader against the real writer: a run folder written by tools/run (write_run_tables,
// run_metrics, finish_run_folder, as `afrlio run` does) loads with every figure in place and
// renders, frame for frame.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/render/run_folder.hpp"
#include "tools/render/png_io.hpp"
#include "tools/render/render_run.hpp"
#include "tools/run/run_folder.hpp"
#include "tools/run/run_metrics.hpp"

namespace afrlio::tests {
namespace {

struct Written {
  std::vector<tools::FrameRecord> frames;
  std::vector<double> errors;
  std::vector<tools::GpsRecord> gps;
};

// 300 frames at 10 Hz on a curve through the synthetic scenario's world, radar mode over frames
// [120, 180), LiDAR degraded over [110, 170); a GNSS epoch every 5 frames, classed by lambda.
Written write_with_run_tools(const std::filesystem::path& dir) {
  Written w;
  tools::begin_run_folder(dir);
  write_file(dir / "scenario.yaml", kSyntheticScenario);
  std::vector<std::pair<double, bool>> degraded_scans;
  for (int k = 0; k < 300; ++k) {
    tools::FrameRecord f;
    f.t = 0.1 * k;
    f.mode = k >= 120 && k < 180 ? fusion::Mode::kRadar : fusion::Mode::kLidar;
    f.gt_lidar_degraded = k >= 110 && k < 170;
    f.degradation_score = f.gt_lidar_degraded ? 0.9 : 0.1;
    f.n_lidar = 1000;
    const double x = -60.0 + 0.5 * k, y = 10.0 * std::sin(0.02 * k);
    f.T_world_body_true.translation() = Eigen::Vector3d(x, y, 0.3);
    f.T_world_body_true.linear() = Eigen::AngleAxisd(0.2 * std::cos(0.02 * k), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    f.T_world_body_est = f.T_world_body_true;
    f.T_world_body_est.translation() += Eigen::Vector3d(0.0, 0.2, 0.0);
    f.T_odom_body = f.T_world_body_est;
    w.frames.push_back(f);
    w.errors.push_back(0.2);
    degraded_scans.emplace_back(f.t, f.gt_lidar_degraded);
    if (k % 5 == 0) {
      tools::GpsRecord g;
      g.t = f.t - 0.02;
      g.fix = k % 50 != 25;  // some epochs without a fix
      g.p_enu = f.T_world_body_true.translation() + Eigen::Vector3d(0.3, -0.2, 0.5);
      g.lambda = 2.0 + (k % 40);
      g.cls = g.lambda > 22.46 ? "abnormal" : g.lambda > 12.59 ? "uncertain" : "normal";
      g.weight = g.lambda > 22.46 ? 0.0 : g.lambda > 12.59 ? 0.5 : 1.0;
      g.outlier_gt = g.lambda > 22.46;
      w.gps.push_back(g);
    }
  }
  tools::write_run_tables(dir, w.frames, w.errors, w.gps);
  const tools::TruthMetrics truth(sensors::SensorsConfig{}, Eigen::Isometry3d::Identity(),
                                  Eigen::Isometry3d::Identity());
  const auto metrics = tools::run_metrics({"synthetic_render", "afrlio", "adaptive", 3, 29.9},
                                          w.frames, w.errors, 0.2, 0.01, w.gps, degraded_scans,
                                          truth, tools::RunTiming{1.0, {}}, false);
  tools::finish_run_folder(dir, metrics);
  return w;
}

TEST(RunWriter, WhatAfrlioRunWritesIsReadFrameForFrame) {
  TempDir root("writer");
  // `afrlio run`'s default folder name: <scenario>-<method>-<gps>-<seed>.
  const std::filesystem::path dir = root.path() / "synthetic_render-afrlio-adaptive-3";
  const Written w = write_with_run_tools(dir);
  const tools::RunData run = tools::load_run(dir);
  ASSERT_EQ(run.timeline.size(), w.frames.size());
  ASSERT_EQ(run.groundtruth.size(), w.frames.size());
  ASSERT_EQ(run.estimate.size(), w.frames.size());
  ASSERT_EQ(run.odometry.size(), w.frames.size());
  EXPECT_TRUE(run.estimate_aligned);
  for (std::size_t i = 0; i < w.frames.size(); ++i) {
    const auto& f = w.frames[i];
    const auto& r = run.timeline[i];
    ASSERT_DOUBLE_EQ(r.t, f.t);
    ASSERT_EQ(r.mode == tools::OdometryMode::kRadar, f.mode == fusion::Mode::kRadar) << i;
    ASSERT_EQ(run.estimate_modes[i], r.mode) << i;
    ASSERT_EQ(r.gt_lidar_degraded, f.gt_lidar_degraded) << i;
    ASSERT_DOUBLE_EQ(r.position_error, w.errors[i]);
    EXPECT_LT((run.groundtruth[i].p_world_body - f.T_world_body_true.translation()).norm(), 1e-12);
    // Aligned, the estimate's constant 0.2 m offset is gone.
    EXPECT_LT((run.estimate[i].p_world_body - f.T_world_body_true.translation()).norm(), 1e-6);
  }
  // The frame of a GNSS epoch carries its verdict; the frames between epochs carry none.
  EXPECT_EQ(run.timeline[0].gps_class, tools::GpsClass::kNormal);
  EXPECT_DOUBLE_EQ(run.timeline[0].gps_lambda, 2.0);
  EXPECT_EQ(run.timeline[1].gps_class, tools::GpsClass::kNone);
  EXPECT_TRUE(std::isnan(run.timeline[1].gps_lambda));
  // gps.csv: the fixes only, in the world frame, with their class, weight and truth.
  std::size_t fixes = 0;
  for (const auto& g : w.gps) fixes += g.fix ? 1 : 0;
  ASSERT_EQ(run.gps.size(), fixes);
  std::size_t j = 0;
  for (const auto& g : w.gps) {
    if (!g.fix) continue;
    const auto& r = run.gps[j++];
    EXPECT_DOUBLE_EQ(r.t, g.t);
    EXPECT_LT((r.p_world - g.p_enu).norm(), 1e-12);
    EXPECT_DOUBLE_EQ(r.weight, g.weight);
    EXPECT_DOUBLE_EQ(r.lambda, g.lambda);
    EXPECT_EQ(r.outlier_gt, g.outlier_gt);
    EXPECT_EQ(r.rejected(), std::string(g.cls) == "abnormal");
  }
  // metrics.json: its "gps" key holds the fix figures, so the policy comes from the folder name.
  EXPECT_EQ(run.summary.scenario, "synthetic_render");
  EXPECT_EQ(run.summary.method, "afrlio");
  EXPECT_EQ(run.summary.gps_policy, "adaptive");
  ASSERT_TRUE(run.summary.ape_rmse_m.has_value());
  EXPECT_DOUBLE_EQ(*run.summary.ape_rmse_m, 0.2);
  EXPECT_FALSE(run.summary.failed);

  const auto written = tools::render_run(dir);
  ASSERT_EQ(written.size(), 3u);
  const tools::Image traj = tools::read_png(dir / "trajectory.png");
  EXPECT_GE(traj.width, 1600);
  EXPECT_GE(traj.height, 1200);
}

TEST(RunWriter, AnOtherFolderNameLeavesThePolicyUnknown) {
  TempDir root("writer-name");
  const std::filesystem::path dir = root.path() / "my-run";
  write_with_run_tools(dir);
  EXPECT_EQ(tools::load_run(dir).summary.gps_policy, "");
}

}  // namespace
}  // namespace afrlio::tests
