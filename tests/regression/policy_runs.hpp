#pragma once
// Shared by the GPS regressions: `afrlio run` once per (method, GPS policy) on one scenario, the
// run folders' metrics.json, and the largest step the back end's correction made.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/shell_command.hpp"
#include "tests/temp_dir.hpp"

namespace afrlio::tools {

struct PolicyRun {
  std::string method, gps;
  std::string name() const { return method + "_" + gps; }
};

struct PolicyResults {
  std::map<std::string, int> status;
  std::map<std::string, nlohmann::json> metrics;

  double ape(const std::string& name) const {
    const auto& m = metrics.at(name);
    return m["ape_rmse_m"].is_number() ? m["ape_rmse_m"].get<double>() : 1e9;
  }
};

// Runs each entry with the scenario's own seed; the folders go under `dir`.
inline PolicyResults run_policies(const std::string& scenario, const std::vector<PolicyRun>& runs,
                                  const std::filesystem::path& dir) {
  PolicyResults r;
  for (const PolicyRun& run : runs) {
    const auto out = dir / run.name();
    const std::string cmd = std::string(AFRLIO_BINARY) + " run " + scenario + " --method " +
                            run.method + " --gps " + run.gps + " --no-render --quiet --out " +
                            out.string() + " 2> " + out.string() + ".log";
    r.status[run.name()] = test_support::shell_status(cmd);
    std::ifstream in(out / "metrics.json");
    if (in) r.metrics[run.name()] = nlohmann::json::parse(in);
  }
  return r;
}

// A test suite over one scenario's policy runs, run once for all its tests: Config provides
// `static const char* folder()` (the temporary folder's tag), `scenario()` and `runs()`.
template <class Config>
class PolicyRunsSuite : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test_support::TempDir(Config::folder());
    results_ = run_policies(Config::scenario(), Config::runs(), dir_->path());
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static double ape(const std::string& name) { return results_.ape(name); }
  // Every run exited 0 and wrote a metrics.json that does not say failed.
  static void expect_every_run_completes() {
    for (const PolicyRun& r : Config::runs()) {
      EXPECT_EQ(results_.status[r.name()], 0) << r.name();
      ASSERT_TRUE(results_.metrics.count(r.name())) << r.name() << ": no metrics.json";
      EXPECT_FALSE(results_.metrics[r.name()]["failed"].template get<bool>()) << r.name();
    }
  }
  static inline test_support::TempDir* dir_ = nullptr;
  static inline PolicyResults results_;
};

inline std::vector<std::pair<double, Eigen::Isometry3d>> read_tum(
    const std::filesystem::path& file) {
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

// The largest step of the online correction C = T_online T_odom^-1 at one frame after t0:
// |C_k p_k - C_(k-1) p_k|, what the GPS moved the fused position by as the robot went (not the
// odometry). online.tum is what the system gave at each frame; estimate.tum is smoothed after.
inline double max_correction_step(const std::filesystem::path& run_folder, double t0) {
  const auto fused = read_tum(run_folder / "online.tum");
  const auto odom = read_tum(run_folder / "odometry.tum");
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

}  // namespace afrlio::tools
