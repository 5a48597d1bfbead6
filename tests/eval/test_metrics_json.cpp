// Metrics JSON writer: non-finite figures as null, full precision, atomic replacement.
#include <gtest/gtest.h>

#include <fstream>
#include <limits>

#include "tests/temp_dir.hpp"
#include "tools/io/metrics_json.hpp"

namespace afrlio::tools {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(MetricsJson, FiniteOrNull) {
  EXPECT_TRUE(finite_or_null(kNaN).is_null());
  EXPECT_TRUE(finite_or_null(kInf).is_null());
  EXPECT_TRUE(finite_or_null(-kInf).is_null());
  EXPECT_EQ(finite_or_null(0.25).get<double>(), 0.25);
  EXPECT_TRUE(finite_or_null(std::optional<double>{}).is_null());
  EXPECT_EQ(finite_or_null(std::optional<double>{2.0}).get<double>(), 2.0);
}

TEST(MetricsJson, NonFiniteAsNullAtAnyDepth) {
  const nlohmann::json in = {{"a", kNaN},
                             {"b", {{"c", kInf}, {"d", 1.5}}},
                             {"e", {1.0, kNaN, 3}},
                             {"f", "text"},
                             {"g", true}};
  const nlohmann::json out = with_non_finite_as_null(in);
  EXPECT_TRUE(out["a"].is_null());
  EXPECT_TRUE(out["b"]["c"].is_null());
  EXPECT_EQ(out["b"]["d"].get<double>(), 1.5);
  EXPECT_TRUE(out["e"][1].is_null());
  EXPECT_EQ(out["e"][2].get<int>(), 3);
  EXPECT_EQ(out["f"], "text");
  EXPECT_EQ(out["g"], true);
}

TEST(MetricsJson, WritesFullPrecisionAtomically) {
  afrlio::test_support::TempDir dir;
  const auto file = dir.path() / "metrics.json";
  const double third = 1.0 / 3.0;
  const double tiny = 4.9406564584124654e-324;
  write_metrics_json(file, {{"ape_rmse_m", third}, {"x", tiny}, {"failed", false}, {"n", kNaN}});
  std::ifstream in(file);
  const nlohmann::json back = nlohmann::json::parse(in);
  EXPECT_EQ(back["ape_rmse_m"].get<double>(), third);  // bit for bit
  EXPECT_EQ(back["x"].get<double>(), tiny);
  EXPECT_TRUE(back["n"].is_null());
  // Replacing an existing file leaves only that file.
  write_metrics_json(file, {{"ape_rmse_m", 2.0}});
  std::ifstream again(file);
  EXPECT_EQ(nlohmann::json::parse(again)["ape_rmse_m"].get<double>(), 2.0);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            1);
}

TEST(MetricsJson, TextEndsWithNewline) {
  const std::string text = metrics_json_text({{"a", 1}}, -1);
  EXPECT_EQ(text, "{\"a\":1}\n");
}

TEST(MetricsJson, MissingFolderThrowsNamingTheFile) {
  afrlio::test_support::TempDir dir;
  const auto file = dir.path() / "no" / "metrics.json";
  try {
    write_metrics_json(file, {{"a", 1}});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace afrlio::tools
