// Scenario regression (issue 8, item 5): the ordering of the paper's smoke table, end to end with
// `afrlio run` on scenarios/smoke_field.yaml (seed 17, GPS off so the front ends are compared):
// LIO degrades in the smoke, RIO survives, AF-RLIO is best; the switch answers the simulator's
// degradation interval. Each figure is read from the run's metrics.json.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/shell_command.hpp"
#include "tests/temp_dir.hpp"

namespace afrlio::tools {
namespace {

using test_support::TempDir;

const std::string kScenario = std::string(AFRLIO_SOURCE_DIR) + "/scenarios/smoke_field.yaml";

class SmokeTable : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("regression_smoke");
    for (const char* method : {"lio", "rio", "afrlio"}) {
      const auto out = dir_->path() / method;
      const std::string cmd = std::string(AFRLIO_BINARY) + " run " + kScenario + " --method " +
                              method + " --gps off --seed 17 --no-render --quiet --out " +
                              out.string() + " 2> " + (dir_->path() / method).string() + ".log";
      status_[method] = test_support::shell_status(cmd);
      std::ifstream in(out / "metrics.json");
      if (in) metrics_[method] = nlohmann::json::parse(in);
    }
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static double ape(const std::string& method) {
    const auto& m = metrics_.at(method);
    return m["ape_rmse_m"].is_number() ? m["ape_rmse_m"].get<double>() : 1e9;
  }
  static inline TempDir* dir_ = nullptr;
  static inline std::map<std::string, int> status_;
  static inline std::map<std::string, nlohmann::json> metrics_;
};

TEST_F(SmokeTable, EveryRunCompletes) {
  for (const char* method : {"lio", "rio", "afrlio"}) {
    EXPECT_EQ(status_[method], 0) << method;
    ASSERT_TRUE(metrics_.count(method)) << method << ": no metrics.json";
    EXPECT_FALSE(metrics_[method]["failed"].get<bool>()) << method;
  }
}

TEST_F(SmokeTable, AfrlioBestThenRioThenLio) {
  ASSERT_EQ(metrics_.size(), 3u);
  const double lio = ape("lio"), rio = ape("rio"), afrlio = ape("afrlio");
  std::printf("[smoke_field] APE lio %.3f rio %.3f afrlio %.3f m\n", lio, rio, afrlio);
  // Measured (seed 17, ground 500 x 200 m): lio 1.091, rio 0.080, afrlio 0.052 m (0.058 before
  // the radar mode kept the LiDAR's well-conditioned directions, 0.054 before afrlio's radar mode
  // inserted LiDAR scans at the filter's pose); on the old 300 x 200 m ground, which ended where
  // the path ends, 1.092 / 0.085 / 0.063. The paper:
  // 12.8 / 0.67 / 0.55.
  EXPECT_LT(afrlio, rio);
  EXPECT_LT(rio, lio);
  EXPECT_LE(afrlio, 0.6 * lio);  // issue 6's smoke gate
  EXPECT_LE(afrlio, 0.9 * rio);
  EXPECT_GE(lio, 2.0 * afrlio);  // LIO degrades in the smoke (measured 20 x)
}

TEST_F(SmokeTable, SwitchAnswersTheDegradation) {
  ASSERT_TRUE(metrics_.count("afrlio"));
  const auto& d = metrics_["afrlio"]["degradation"];
  ASSERT_FALSE(d["gt_intervals"].empty()) << "the simulator reports no degradation";
  EXPECT_GE(d["detected_intervals"].get<int>(), 1);
  ASSERT_TRUE(d["detection_delay_s"].is_number());
  EXPECT_LE(d["detection_delay_s"].get<double>(), 0.5);
  ASSERT_TRUE(d["recovery_delay_s"].is_number());
  EXPECT_LE(d["recovery_delay_s"].get<double>(), 2.0);
  // lio never switches: the method is a policy.
  EXPECT_TRUE(metrics_["lio"]["switches"].empty());
}

}  // namespace
}  // namespace afrlio::tools
