// Scenario regression (issues 7 and 8): the GPS policies where the GPS matters, end to end with
// `afrlio run` on scenarios/tunnel_gnss_long.yaml (its own seed): a car at 15 m/s through a
// 1200 m tunnel, 80 s without a fix, multipath at both portals. The radar-inertial odometry leaves
// the tunnel about 1.7 m low (its pitch drifts with the accelerometer bias); what each policy makes
// of the fixes after the exit decides the final trajectory (estimate.tum, smoothed over the run).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "tests/regression/policy_runs.hpp"

namespace afrlio::tools {
namespace {

const std::string kScenario =
    std::string(AFRLIO_SOURCE_DIR) + "/scenarios/tunnel_gnss_long.yaml";
const std::vector<PolicyRun> kRuns = {{"afrlio", "off"},
                                      {"afrlio", "constant"},
                                      {"afrlio", "threshold"},
                                      {"afrlio", "adaptive"}};

struct LongTunnelGpsConfig {
  static const char* folder() { return "regression_tunnel_long"; }
  static const std::string& scenario() { return kScenario; }
  static const std::vector<PolicyRun>& runs() { return kRuns; }
};
using LongTunnelGps = PolicyRunsSuite<LongTunnelGpsConfig>;

TEST_F(LongTunnelGps, EveryRunCompletes) { expect_every_run_completes(); }

// Issue 7's gates: adaptive at most 0.5 x threshold and 0.2 x constant; the paper's ordering
// Adaptive < Threshold < Constant (issue 8); the GPS never worse than none.
TEST_F(LongTunnelGps, AdaptiveBeatsThresholdAndConstant) {
  ASSERT_EQ(results_.metrics.size(), kRuns.size());
  const double off = ape("afrlio_off"), constant = ape("afrlio_constant");
  const double threshold = ape("afrlio_threshold");
  const double adaptive = ape("afrlio_adaptive");
  std::printf("[tunnel_gnss_long] APE off %.3f constant %.3f threshold %.3f adaptive %.3f m\n",
              off, constant, threshold, adaptive);
  // Measured (seed 15, session 12): off 0.754, constant 1.500, threshold 0.886, adaptive 0.188 m.
  EXPECT_LE(adaptive, 0.5 * threshold);
  EXPECT_LE(adaptive, 0.2 * constant);
  EXPECT_LT(threshold, constant);
  EXPECT_LE(adaptive, 0.5 * off);
  EXPECT_GE(constant, 1.2 * off);  // constant: visibly corrupted by the portal outliers
}

// Threshold-GPS's failure: the drift out of the tunnel fails its one test, and with no way back
// it leaves every fix after the exit out. Adaptive-GPS's recovery re-references and takes them.
TEST_F(LongTunnelGps, ThresholdLocksOutAfterTheTunnelAdaptiveDoesNot) {
  const auto& a = results_.metrics.at("afrlio_adaptive")["gps"];
  const auto& t = results_.metrics.at("afrlio_threshold")["gps"];
  std::printf("[tunnel_gnss_long] inlier acceptance adaptive %.3f threshold %.3f\n",
              a["inlier_acceptance"].get<double>(), t["inlier_acceptance"].get<double>());
  EXPECT_GE(a["inlier_acceptance"].get<double>(), 0.9);
  EXPECT_LT(t["inlier_acceptance"].get<double>(), 0.7);
}

TEST_F(LongTunnelGps, AdaptiveGatesTheOutliers) {
  const auto& g = results_.metrics.at("afrlio_adaptive")["gps"];
  ASSERT_GT(g["outliers_gt"].get<int>(), 20) << "the portals gave no multipath";
  std::printf("[tunnel_gnss_long] adaptive outlier recall %.3f, inlier acceptance %.3f\n",
              g["outlier_recall"].get<double>(), g["inlier_acceptance"].get<double>());
  // Measured 0.980 and 0.944; issue 7 asks at least 0.95 and 0.9.
  EXPECT_GE(g["outlier_recall"].get<double>(), 0.95);
  EXPECT_GE(g["inlier_acceptance"].get<double>(), 0.9);
}

TEST_F(LongTunnelGps, NoJumpWhenTheGpsReturns) {
  // The exit portal is at x = 1400 m, about 94 s in.
  const double step = max_correction_step(dir_->path() / "afrlio_adaptive", 90.0);
  std::printf("[tunnel_gnss_long] adaptive: largest online correction step after the tunnel "
              "%.3f m\n", step);
  EXPECT_LE(step, 3.0 * 0.5);  // 3 sigma of the reported horizontal fix noise
}

}  // namespace
}  // namespace afrlio::tools
