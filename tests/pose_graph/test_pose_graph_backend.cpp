// The Backend on synthetic drives: lambda follows chi2(6) on consistent data (this validates A,
// including the grown covariance across gaps), biased fixes are abnormal, the lever arm and the
// alignment are applied, the correction is what the fused poses use, bad input throws.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "drive_runner.hpp"
#include "fusion/pose_graph_frames.hpp"

namespace afrlio::test {
namespace {

fusion::BackendConfig config_for(fusion::GpsPolicy policy, const DriveConfig& dc) {
  fusion::BackendConfig c;
  c.policy = policy;
  c.p_body_antenna = dc.p_body_antenna;
  return c;
}

struct LambdaStats {
  std::vector<double> values;
  double mean() const {
    double s = 0.0;
    for (double v : values) s += v;
    return s / static_cast<double>(values.size());
  }
  double quantile(double q) const {
    std::vector<double> v = values;
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
  }
  double fraction_above(double x) const {
    return static_cast<double>(
               std::count_if(values.begin(), values.end(), [x](double v) { return v > x; })) /
           static_cast<double>(values.size());
  }
};

// Open sky, a curving road (heading changes, lever arm 1.5 m to the side), consistent drift:
// lambda ~ chi2(6): mean 6, 95% quantile 12.59. The reference antenna is the graph's estimate with
// its marginal covariance (with the one fix's covariance in its place instead: mean 4.3, 1.1%
// above 12.59: too loose).
TEST(Backend, LambdaFollowsChiSquareSixOnConsistentData) {
  DriveConfig dc;
  dc.tunnel = false;
  dc.duration = 100.0;
  dc.wiggle_amplitude = 15.0;
  dc.wiggle_length = 300.0;
  dc.p_body_antenna = Eigen::Vector3d(0.3, 1.5, 0.8);
  dc.sigma_rot_yaw = 3e-4;
  dc.sigma_trans = 0.02;
  LambdaStats stats;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const RunResult r =
        run_drive(make_drive(dc, seed), config_for(fusion::GpsPolicy::kAdaptive, dc));
    for (const auto& rep : r.reports) {
      if (std::isfinite(rep.lambda)) stats.values.push_back(rep.lambda);
    }
  }
  ASSERT_GT(stats.values.size(), 1500u);
  const double mean = stats.mean();
  const double q95 = stats.quantile(0.95);
  std::printf(
      "consistent data: %zu fixes, lambda mean %.3f, 95%% quantile %.3f, above 12.59: %.4f\n",
      stats.values.size(), mean, q95, stats.fraction_above(12.59));
  EXPECT_NEAR(mean, 6.0, 0.5);
  EXPECT_NEAR(q95, 12.59, 1.2);
  EXPECT_NEAR(stats.fraction_above(12.59), 0.05, 0.02);
}

// Gaps of 10-30 s: the first fix after each gap is tested over the whole gap with the grown
// odometry covariance, and stays chi2(6)-sized.
TEST(Backend, LambdaAcrossGapsUsesTheGrownCovariance) {
  DriveConfig dc;
  dc.tunnel = false;
  dc.duration = 200.0;
  dc.sigma_rot_yaw = 3e-4;
  dc.sigma_trans = 0.02;
  for (double x = 150.0; x + 300.0 < dc.speed * dc.duration; x += 350.0) {
    dc.gaps.emplace_back(x, x + 100.0 + std::fmod(x, 200.0));  // 100-300 m at 10 m/s
  }
  LambdaStats after_gap;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Drive d = make_drive(dc, seed);
    const RunResult r = run_drive(d, config_for(fusion::GpsPolicy::kAdaptive, dc));
    for (std::size_t j = 1; j < r.reports.size(); ++j) {
      if (r.reports[j].t - r.reports[j - 1].t > 5.0 && std::isfinite(r.reports[j].lambda)) {
        after_gap.values.push_back(r.reports[j].lambda);
      }
    }
  }
  ASSERT_GE(after_gap.values.size(), 12u);
  std::printf("after gaps: %zu fixes, lambda mean %.3f, max %.3f\n", after_gap.values.size(),
              after_gap.mean(), after_gap.quantile(1.0));
  EXPECT_GT(after_gap.mean(), 2.5);
  EXPECT_LT(after_gap.mean(), 10.0);
  EXPECT_LT(after_gap.quantile(1.0), 30.0);
}

// Isolated silent multipath bursts of 5-20 m in open sky are abnormal, every one.
TEST(Backend, BiasedFixesOfFiveToTwentyMetresAreAbnormal) {
  DriveConfig dc;
  dc.tunnel = false;
  dc.duration = 100.0;
  Drive d = make_drive(dc, 7);
  sensors::Rng rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int biased = 0;
  for (std::size_t j = 60; j < d.fixes.size(); j += 40) {
    // A burst of 5 fixes (1 s), fixed bias of 5-20 m in a random horizontal direction.
    const double mag = 5.0 + 15.0 * u(rng), dir = 2.0 * M_PI * u(rng);
    for (std::size_t k = j; k < j + 5 && k < d.fixes.size(); ++k) {
      d.fixes[k].fix.p_enu += Eigen::Vector3d(mag * std::cos(dir), mag * std::sin(dir), 0.0);
      d.fixes[k].outlier = true;
      ++biased;
    }
  }
  for (auto policy : {fusion::GpsPolicy::kAdaptive, fusion::GpsPolicy::kThreshold}) {
    const RunResult r = run_drive(d, config_for(policy, dc));
    int abnormal = 0;
    for (std::size_t j = 0; j < r.reports.size(); ++j) {
      if (r.outlier[j] && r.reports[j].cls == fusion::GpsClass::kAbnormal &&
          r.reports[j].weight == 0.0)
        ++abnormal;
    }
    EXPECT_EQ(abnormal, biased) << fusion::to_string(policy);
    const GateScore s = score_gate(r);
    EXPECT_GE(s.acceptance(), 0.95) << fusion::to_string(policy);
  }
}

// The alignment recovers ENU, the fused estimate uses the correction, keyframes follow the
// distance threshold, and the lever arm matters on a curving road.
TEST(Backend, AlignmentCorrectionKeyframesAndLeverArm) {
  DriveConfig dc;
  dc.tunnel = false;
  dc.duration = 60.0;
  dc.wiggle_amplitude = 20.0;
  dc.wiggle_length = 200.0;
  dc.p_body_antenna = Eigen::Vector3d(0.0, 2.0, 0.8);
  const Drive d = make_drive(dc, 3);
  fusion::Backend backend(config_for(fusion::GpsPolicy::kAdaptive, dc));
  std::size_t next = 0;
  for (const auto& s : d.odometry) {
    while (next < d.fixes.size() && d.fixes[next].fix.t <= s.t)
      backend.add_gps(d.fixes[next++].fix);
    backend.add_odometry(s);
    const Eigen::Isometry3d fused = backend.fused(s.T_odom_body);
    EXPECT_LT((fused.matrix() - (backend.T_world_odom() * s.T_odom_body).matrix()).norm(), 1e-12);
  }
  ASSERT_TRUE(backend.alignment());
  const fusion::GpsAlignment& a = *backend.alignment();
  // The odometry frame starts at the truth, so ENU-from-world is the drive's T_enu_world.
  EXPECT_LT(std::abs(std::remainder(a.yaw_rad - dc.enu_yaw, 2 * M_PI)),
            3.0 * a.yaw_sigma_rad + 1e-3);
  EXPECT_LT((backend.T_enu_world()->translation() - dc.enu_offset).norm(), 1.0);
  // Keyframes: every ~1 m frame step, or every second one when a noisy step fell under 1 m.
  const auto kfs = backend.keyframes();
  EXPECT_GT(kfs.size(), 0.9 * static_cast<double>(d.odometry.size()));
  for (std::size_t k = 1; k < kfs.size(); ++k) {
    const Eigen::Isometry3d step = kfs[k - 1].T_odom_body.inverse() * kfs[k].T_odom_body;
    EXPECT_TRUE(step.translation().norm() >= 1.0 || Eigen::AngleAxisd(step.linear()).angle() >= 0.1)
        << k;
    EXPECT_LT(step.translation().norm(), 2.3) << k;
  }

  // The same drive with the lever arm left out: worse positions in ENU (the lateral antenna turns
  // with the heading on the curving road; the trajectory's shape stays the odometry's).
  fusion::BackendConfig no_lever = config_for(fusion::GpsPolicy::kAdaptive, dc);
  no_lever.p_body_antenna.setZero();
  const RunResult with = run_drive(d, config_for(fusion::GpsPolicy::kAdaptive, dc));
  const RunResult without = run_drive(d, no_lever);
  std::printf("lever arm: ENU RMSE %.3f m with, %.3f m without (APE %.3f, %.3f m)\n",
              with.enu_rmse, without.enu_rmse, with.ape_rmse, without.ape_rmse);
  EXPECT_LT(with.enu_rmse, 0.6 * without.enu_rmse);
  EXPECT_LT(with.enu_rmse, 0.3);
}

TEST(Backend, RejectsBadInput) {
  fusion::Backend backend{fusion::BackendConfig{}};
  fusion::OdometrySample s;
  s.t = 1.0;
  backend.add_odometry(s);
  s.t = 0.5;
  EXPECT_THROW(backend.add_odometry(s), std::invalid_argument);
  s.t = 2.0;
  s.T_odom_body.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(backend.add_odometry(s), std::invalid_argument);
  sensors::GnssFix f;
  f.t = 1.5;
  f.fix = true;
  f.sigma_h = 0.0;
  f.sigma_v = 1.0;
  f.sigma_vel = 0.1;
  EXPECT_THROW(backend.add_gps(f), std::invalid_argument);
  f.sigma_h = 0.5;
  backend.add_gps(f);
  f.t = 1.0;
  EXPECT_THROW(backend.add_gps(f), std::invalid_argument);
  // A no-fix epoch is reported as none.
  f.t = 1.6;
  f.fix = false;
  backend.add_gps(f);
  fusion::BackendConfig bad;
  bad.gate.t_max = 1.0;
  EXPECT_THROW(fusion::Backend{bad}, std::invalid_argument);
  bad = fusion::BackendConfig{};
  bad.keyframes.min_distance_m = -1.0;
  EXPECT_THROW(fusion::Backend{bad}, std::invalid_argument);
}

// Composition of increment covariances: composing two steps equals the Monte-Carlo spread.
TEST(OdometryBuffer, IncrementCovarianceComposesLikeTheGroup) {
  sensors::Rng rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Isometry3d T_ab = Eigen::Isometry3d::Identity();
  T_ab.linear() =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 0.3, 1.0).normalized()).toRotationMatrix();
  T_ab.translation() = Eigen::Vector3d(2.0, 0.5, -0.3);
  Eigen::Isometry3d T_bc = Eigen::Isometry3d::Identity();
  T_bc.linear() =
      Eigen::AngleAxisd(-0.7, Eigen::Vector3d(0.5, -0.1, 1.0).normalized()).toRotationMatrix();
  T_bc.translation() = Eigen::Vector3d(-1.0, 3.0, 0.4);
  const fusion::Matrix6d S_ab =
      (Eigen::Matrix<double, 6, 1>() << 1e-4, 2e-4, 3e-4, 1e-3, 2e-3, 1e-3).finished().asDiagonal();
  const fusion::Matrix6d S_bc =
      (Eigen::Matrix<double, 6, 1>() << 3e-4, 1e-4, 2e-4, 2e-3, 1e-3, 3e-3).finished().asDiagonal();
  auto perturb = [&](const Eigen::Isometry3d& T, const fusion::Matrix6d& S) {
    Eigen::Matrix<double, 6, 1> xi;
    for (int i = 0; i < 6; ++i) xi(i) = std::sqrt(S(i, i)) * n(rng);
    Eigen::Isometry3d out = T;
    out.linear() =
        T.linear() *
        Eigen::AngleAxisd(xi.head<3>().norm(), xi.head<3>().normalized()).toRotationMatrix();
    out.translation() = T.translation() + T.linear() * xi.tail<3>();
    return out;
  };
  const Eigen::Isometry3d T_ac = T_ab * T_bc;
  fusion::Matrix6d S_mc = fusion::Matrix6d::Zero();
  const int N = 40000;
  for (int k = 0; k < N; ++k) {
    const Eigen::Isometry3d E = T_ac.inverse() * (perturb(T_ab, S_ab) * perturb(T_bc, S_bc));
    Eigen::Matrix<double, 6, 1> xi;
    const Eigen::AngleAxisd aa(E.linear());
    xi.head<3>() = aa.angle() * aa.axis();
    xi.tail<3>() = E.translation();  // t' = t + R dp  =>  dp = R^T (t' - t)
    S_mc += xi * xi.transpose() / N;
  }
  const fusion::Matrix6d S = fusion::compose_increment_covariance(S_ab, T_bc, S_bc);
  EXPECT_LT((S - S_mc).cwiseAbs().maxCoeff(), 0.05 * S.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace afrlio::test
