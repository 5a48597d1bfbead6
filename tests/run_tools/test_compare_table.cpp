// compare's configurations and tables (tools/run/compare_table.hpp) from synthetic run results.
#include <gtest/gtest.h>

#include <set>

#include "tools/run/compare_table.hpp"

namespace afrlio::tools {
namespace {

RunResult result(const std::string& method, const std::string& gps, std::uint64_t seed,
                 double ape, double rpe, RunStatus status = RunStatus::kOk) {
  RunResult r;
  r.spec = {method, gps, seed, "out/" + method + "-" + gps + "/" + std::to_string(seed)};
  r.status = status;
  if (status != RunStatus::kCrashed)
    r.metrics = {{"ape_rmse_m", ape}, {"rpe_rmse_m", rpe}, {"failed", status != RunStatus::kOk}};
  if (status != RunStatus::kOk) r.reason = "synthetic failure";
  return r;
}

std::vector<RunResult> synthetic() {
  std::vector<RunResult> all;
  for (std::uint64_t seed : {1, 2}) {
    const double d = seed == 1 ? -0.01 : 0.01;
    all.push_back(result("lio", "adaptive", seed, 12.8 + d, 0.141));
    all.push_back(result("rio", "adaptive", seed, 0.67 + d, 0.116));
    all.push_back(result("lrio", "adaptive", seed, 0.63 + d, 0.115));
    all.push_back(result("afrlio", "adaptive", seed, 0.55 + d, 0.114));
    all.push_back(result("afrlio", "threshold", seed, 0.9 + d, 0.12,
                         seed == 2 ? RunStatus::kDiverged : RunStatus::kOk));
    all.push_back(result("afrlio", "constant", seed, 0, 0, RunStatus::kCrashed));
    all.push_back(result("afrlio", "off", seed, 1.5 + d, 0.13));
  }
  return all;
}

TEST(CompareTable, SevenConfigurationsEachOnce) {
  const auto configs = compare_configs();
  ASSERT_EQ(configs.size(), 7u);
  std::set<std::string> names;
  for (const auto& c : configs) names.insert(c.method + "-" + c.gps);
  EXPECT_EQ(names.size(), 7u);
  for (const auto& c : method_table_configs()) EXPECT_TRUE(names.count(c.method + "-" + c.gps));
  for (const auto& c : gps_table_configs()) EXPECT_TRUE(names.count(c.method + "-" + c.gps));
  EXPECT_EQ(compare_run_folder("d", {"rio", "adaptive"}, 4), std::filesystem::path("d/rio-adaptive/4"));
}

TEST(CompareTable, NumbersKeepThreeSignificantDigits) {
  EXPECT_EQ(table_number(12.8), "12.8");
  EXPECT_EQ(table_number(0.1414), "0.141");
  EXPECT_EQ(table_number(0.67), "0.670");
  EXPECT_EQ(table_number(1.234), "1.23");
  EXPECT_EQ(table_number(123.4), "123");
  EXPECT_EQ(table_number(std::nan("")), "n/a");
}

TEST(CompareTable, MarkdownIsShapedLikeThePapersTables) {
  const std::string md =
      compare_markdown({"demo", {1, 2}, 60.0}, synthetic(), {"ape_methods.png", "ape_gps.png"});
  EXPECT_NE(md.find("| | LIO | RIO | LRIO | AF-RLIO |"), std::string::npos) << md;
  EXPECT_NE(md.find("| | Constant-GPS | Threshold-GPS | Adaptive-GPS | GPS off |"),
            std::string::npos) << md;
  // Mean -+ sample std over two seeds, the best APE in bold.
  EXPECT_NE(md.find("| demo | 12.8 ± 0.014 / 0.141 ± 0.000 | 0.670 ± 0.014 / 0.116 ± 0.000 |"),
            std::string::npos) << md;
  EXPECT_NE(md.find("**0.550 ± 0.014 / 0.114 ± 0.000**"), std::string::npos) << md;
  // A crashed configuration, and one seed of two diverged.
  EXPECT_NE(md.find("| failed (2/2) |"), std::string::npos) << md;
  EXPECT_NE(md.find("0.890 / 0.120 (1/2 failed)"), std::string::npos) << md;
  EXPECT_NE(md.find("![APE per method](ape_methods.png)"), std::string::npos);
  EXPECT_NE(md.find("## Failed runs"), std::string::npos);
  EXPECT_NE(md.find("afrlio / threshold, seed 2: diverged"), std::string::npos) << md;
}

TEST(CompareTable, JsonHoldsEveryConfiguration) {
  const auto j = compare_json({"demo", {1, 2}, 60.0}, synthetic());
  EXPECT_EQ(j["scenario"], "demo");
  EXPECT_EQ(j["seeds"], nlohmann::json::array({1, 2}));
  ASSERT_EQ(j["configurations"].size(), 7u);
  for (const auto& c : j["configurations"]) {
    EXPECT_EQ(c["runs"], 2);
    EXPECT_EQ(c["per_run"].size(), 2u);
  }
  const auto& afrlio = j["configurations"][3];
  EXPECT_EQ(afrlio["method"], "afrlio");
  EXPECT_EQ(afrlio["gps"], "adaptive");
  EXPECT_NEAR(afrlio["figures"]["ape_rmse_m"]["mean"].get<double>(), 0.55, 1e-12);
  const auto& constant = j["configurations"][4];
  EXPECT_EQ(constant["gps"], "constant");
  EXPECT_DOUBLE_EQ(constant["failure_rate"].get<double>(), 1.0);
  EXPECT_EQ(j["tables"]["methods"].size(), 4u);
}

}  // namespace
}  // namespace afrlio::tools
