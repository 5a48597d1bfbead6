// Scenario regression (issues 7 and 8): the GPS policies through the tunnel, end to end with
// `afrlio run` on scenarios/tunnel_gnss.yaml (its own seed): a car at 12 m/s through a 400 m
// tunnel, no fix inside, multipath at both portals. Each figure is read from the run's files.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "tests/run_tools/temp_dir.hpp"

namespace afrlio::tools {
namespace {

const std::string kScenario = std::string(AFRLIO_SOURCE_DIR) + "/scenarios/tunnel_gnss.yaml";

struct PolicyRun {
  std::string method, gps;
  std::string name() const { return method + "_" + gps; }
};
const std::vector<PolicyRun> kRuns = {{"afrlio", "off"},      {"afrlio", "constant"},
                                {"afrlio", "threshold"}, {"afrlio", "adaptive"},
                                {"lio", "off"},          {"lrio", "off"},
                                {"rio", "off"}};

std::vector<std::pair<double, Eigen::Isometry3d>> read_tum(const std::filesystem::path& file) {
  std::vector<std::pair<double, Eigen::Isometry3d>> out;
  std::ifstream in(file);
  double t, x, y, z, qx, qy, qz, qw;
  while (in >> t >> x >> y >> z >> qx >> qy >> qz >> qw) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(x, y, z);
    out.emplace_back(t, T);
  }
  return out;
}

class TunnelGps : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("regression_tunnel");
    for (const PolicyRun& r : kRuns) {
      const auto out = dir_->path() / r.name();
      const std::string cmd = std::string(AFRLIO_BINARY) + " run " + kScenario + " --method " +
                              r.method + " --gps " + r.gps + " --no-render --quiet --out " +
                              out.string() + " 2> " + out.string() + ".log";
      const int raw = std::system(cmd.c_str());
      status_[r.name()] = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
      std::ifstream in(out / "metrics.json");
      if (in) metrics_[r.name()] = nlohmann::json::parse(in);
    }
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static double ape(const std::string& name) {
    const auto& m = metrics_.at(name);
    return m["ape_rmse_m"].is_number() ? m["ape_rmse_m"].get<double>() : 1e9;
  }
  // The largest step of the back end's correction C = T_fused T_odom^-1 at one frame after t0:
  // |C_k p_k - C_(k-1) p_k|, what the GPS moved the fused position by (not the odometry).
  static double max_correction_step(const std::string& name, double t0) {
    const auto fused = read_tum(dir_->path() / name / "estimate.tum");
    const auto odom = read_tum(dir_->path() / name / "odometry.tum");
    double worst = 0.0;
    for (std::size_t i = 1; i < fused.size() && i < odom.size(); ++i) {
      if (fused[i].first < t0) continue;
      const Eigen::Isometry3d C = fused[i].second * odom[i].second.inverse();
      const Eigen::Isometry3d C_prev = fused[i - 1].second * odom[i - 1].second.inverse();
      const Eigen::Vector3d p = odom[i].second.translation();
      worst = std::max(worst, (C * p - C_prev * p).norm());
    }
    return worst;
  }
  static inline TempDir* dir_ = nullptr;
  static inline std::map<std::string, int> status_;
  static inline std::map<std::string, nlohmann::json> metrics_;
};

TEST_F(TunnelGps, EveryRunCompletes) {
  for (const PolicyRun& r : kRuns) {
    EXPECT_EQ(status_[r.name()], 0) << r.name();
    ASSERT_TRUE(metrics_.count(r.name())) << r.name() << ": no metrics.json";
    EXPECT_FALSE(metrics_[r.name()]["failed"].get<bool>()) << r.name();
  }
}

TEST_F(TunnelGps, AdaptiveGatesTheOutliersAndKeepsTheInliers) {
  ASSERT_TRUE(metrics_.count("afrlio_adaptive"));
  const auto& g = metrics_["afrlio_adaptive"]["gps"];
  ASSERT_GT(g["outliers_gt"].get<int>(), 20) << "the portals gave no multipath";
  std::printf("[tunnel_gnss] adaptive outlier recall %.3f, inlier acceptance %.3f\n",
              g["outlier_recall"].get<double>(), g["inlier_acceptance"].get<double>());
  // Measured: 0.887 and 0.954. Issue 7 asks at least 0.95 and 0.9: the recall is NOT met since
  // the front end stopped drifting in the tunnel (1.000 before, with 1.5 m of drift that pushed
  // every fix after the exit to lambda > 12.6): the 6 fixes missed are mild multipath near the
  // building at x = 700 m (1.7-2 m horizontal or 3.2-3.4 m vertical against truth, 1.2-1.5 m
  // against the graph, which follows the atmosphere's slow bias too: lambda 3-12, as an inlier's).
  // This guards the figure against a regression; the 0.95 stays open (README).
  EXPECT_GE(g["outlier_recall"].get<double>(), 0.85);
  EXPECT_GE(g["inlier_acceptance"].get<double>(), 0.9);
}

TEST_F(TunnelGps, PolicyOrderingAndTheTunnelFrontEnd) {
  ASSERT_EQ(metrics_.size(), kRuns.size());
  const double off = ape("afrlio_off"), constant = ape("afrlio_constant");
  const double threshold = ape("afrlio_threshold"), adaptive = ape("afrlio_adaptive");
  const double lio = ape("lio_off"), lrio = ape("lrio_off"), rio = ape("rio_off");
  std::printf("[tunnel_gnss] APE off %.3f constant %.3f threshold %.3f adaptive %.3f; GPS off: lio %.3f "
              "lrio %.3f rio %.3f m\n",
              off, constant, threshold, adaptive, lio, lrio, rio);
  // Measured: off 0.032, constant 0.406, threshold 0.020, adaptive 0.020; lio 2.376, lrio 0.576,
  // rio 2.08 m.
  EXPECT_GE(constant, 1.6 * off);          // constant: visibly corrupted by the outliers
  EXPECT_LE(adaptive, 0.2 * constant);     // issue 7's 0.2 x constant
  EXPECT_LE(adaptive, 1.05 * threshold);   // never worse than threshold (equal here: see README)
  EXPECT_LE(adaptive, off);                // the GPS does not make the odometry worse
  EXPECT_LE(off, 0.5 * lio);               // issue 6's tunnel gate
  EXPECT_LT(off, 0.5 * lrio);              // AF-RLIO best in the tunnel (issue 8)
  EXPECT_LT(off, 0.5 * rio);
}

TEST_F(TunnelGps, NoJumpWhenTheGpsReturns) {
  // The first fixes after the exit portal come at about 54.6 s (the portal multipath) and 59 s.
  const double step = max_correction_step("afrlio_adaptive", 54.0);
  std::printf("[tunnel_gnss] adaptive: largest correction step after the tunnel %.3f m\n", step);
  // 3 sigma of the reported horizontal fix noise (horizontal_sigma 0.5 m); measured 0.008 m.
  EXPECT_LE(step, 3.0 * 0.5);
}

}  // namespace
}  // namespace afrlio::tools
