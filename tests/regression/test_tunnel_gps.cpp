// Scenario regression (issues 7 and 8): the GPS policies through the tunnel, end to end with
// `afrlio run` on scenarios/tunnel_gnss.yaml (its own seed): a car at 12 m/s through a 400 m
// tunnel, no fix inside, multipath at both portals. Each figure is read from the run's files.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/regression/policy_runs.hpp"

namespace afrlio::tools {
namespace {

const std::string kScenario = std::string(AFRLIO_SOURCE_DIR) + "/scenarios/tunnel_gnss.yaml";

const std::vector<PolicyRun> kRuns = {{"afrlio", "off"},      {"afrlio", "constant"},
                                      {"afrlio", "threshold"}, {"afrlio", "adaptive"},
                                      {"lio", "off"},          {"lrio", "off"},
                                      {"rio", "off"}};

struct TunnelGpsConfig {
  static const char* folder() { return "regression_tunnel"; }
  static const std::string& scenario() { return kScenario; }
  static const std::vector<PolicyRun>& runs() { return kRuns; }
};
using TunnelGps = PolicyRunsSuite<TunnelGpsConfig>;

TEST_F(TunnelGps, EveryRunCompletes) { expect_every_run_completes(); }

TEST_F(TunnelGps, AdaptiveGatesTheOutliersAndKeepsTheInliers) {
  ASSERT_TRUE(results_.metrics.count("afrlio_adaptive"));
  const auto& g = results_.metrics["afrlio_adaptive"]["gps"];
  ASSERT_GT(g["outliers_gt"].get<int>(), 20) << "the portals gave no multipath";
  std::printf("[tunnel_gnss] adaptive outlier recall %.3f, inlier acceptance %.3f\n",
              g["outlier_recall"].get<double>(), g["inlier_acceptance"].get<double>());
  // Measured: 0.906 and 0.954. Issue 7 asks at least 0.95 and 0.9: the recall is NOT met here
  // (it is on tunnel_gnss_long: regression_tunnel_gps_long): the 5 fixes missed are mild
  // multipath near the building at x = 700 m (1.5-2 m horizontal against sigma 0.5, 3-4 sigma),
  // tested against the graph, which follows the fixes' slow bias too: lambda 3-12, as an inlier's.
  // This guards the figure against a regression.
  EXPECT_GE(g["outlier_recall"].get<double>(), 0.85);
  EXPECT_GE(g["inlier_acceptance"].get<double>(), 0.9);
}

TEST_F(TunnelGps, PolicyOrderingAndTheTunnelFrontEnd) {
  ASSERT_EQ(results_.metrics.size(), kRuns.size());
  const double off = ape("afrlio_off"), constant = ape("afrlio_constant");
  const double threshold = ape("afrlio_threshold"), adaptive = ape("afrlio_adaptive");
  const double lio = ape("lio_off"), lrio = ape("lrio_off"), rio = ape("rio_off");
  const auto online = [](const std::string& name) {
    const auto& m = results_.metrics.at(name)["online"]["ape_rmse_m"];
    return m.is_number() ? m.get<double>() : 1e9;
  };
  const double adaptive_online = online("afrlio_adaptive");
  std::printf("[tunnel_gnss] APE off %.3f constant %.3f threshold %.3f adaptive %.3f (online "
              "%.3f); GPS off: lio %.3f lrio %.3f rio %.3f m\n",
              off, constant, threshold, adaptive, adaptive_online, lio, lrio, rio);
  // Measured: off 0.032, constant 0.627, threshold 0.134, adaptive 0.130 (online 0.028); lio
  // 2.376, lrio 0.576, rio 2.08 m. The front end drifts 0.01% here, so the fixes (0.5 / 1 m) can
  // only add their own error to the final trajectory: the fixes after the exit are about 1.3 m
  // high for 15 s and the smoothing tilts the last 200 m by 0.5 mrad towards them. The policies'
  // gates are measured where the GPS matters: regression_tunnel_gps_long.
  EXPECT_GE(constant, 3.0 * adaptive);         // constant: visibly corrupted by the outliers
  EXPECT_LE(adaptive, 1.05 * threshold);       // never worse than threshold
  EXPECT_LE(adaptive, 0.2);                    // within 0.2 m on the final trajectory
  EXPECT_LE(adaptive_online, off);             // online, the GPS does not make it worse
  EXPECT_LE(off, 0.5 * lio);                   // issue 6's tunnel gate
  EXPECT_LT(off, 0.5 * lrio);                  // AF-RLIO best in the tunnel (issue 8)
  EXPECT_LT(off, 0.5 * rio);
}

TEST_F(TunnelGps, NoJumpWhenTheGpsReturns) {
  // The first fixes after the exit portal come at about 54.6 s (the portal multipath) and 59 s.
  const double step = max_correction_step(dir_->path() / "afrlio_adaptive", 54.0);
  std::printf("[tunnel_gnss] adaptive: largest correction step after the tunnel %.3f m\n", step);
  // 3 sigma of the reported horizontal fix noise (horizontal_sigma 0.5 m).
  EXPECT_LE(step, 3.0 * 0.5);
}

}  // namespace
}  // namespace afrlio::tools
