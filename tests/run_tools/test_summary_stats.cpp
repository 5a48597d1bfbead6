// Summary statistics (tools/run/summary_stats.hpp) against values computed independently with
// numpy / scipy: np.mean, np.std(ddof=1), np.percentile (linear), scipy.stats.t.ppf.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "tools/run/summary_stats.hpp"

namespace afrlio::tools {
namespace {

TEST(SummaryStats, StudentTQuantileMatchesTables) {
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706204736, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.776445105, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.975, 9), 2.262157163, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.975, 30), 2.042272456, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.975, 1e7), 1.959964, 1e-5);  // tends to the normal's
  EXPECT_NEAR(student_t_quantile(0.025, 9), -2.262157163, 1e-8);
  EXPECT_THROW(student_t_quantile(1.0, 3), std::invalid_argument);
  EXPECT_THROW(student_t_quantile(0.5, 0), std::invalid_argument);
}

TEST(SummaryStats, PercentileInterpolatesLinearly) {
  const std::vector<double> x = {10, 1, 9, 2, 8, 3, 7, 4, 6, 5};  // unsorted on purpose
  EXPECT_DOUBLE_EQ(percentile(x, 0.95), 9.55);                   // np.percentile(x, 95)
  EXPECT_DOUBLE_EQ(percentile(x, 0.5), 5.5);
  EXPECT_DOUBLE_EQ(percentile(x, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(x, 1.0), 10.0);
  EXPECT_DOUBLE_EQ(percentile({3.0, 1.0, 2.0, 4.0}, 0.25), 1.75);
  EXPECT_THROW(percentile({}, 0.5), std::invalid_argument);
  EXPECT_THROW(percentile({1.0}, 1.5), std::invalid_argument);
}

TEST(SummaryStats, SummaryOfASample) {
  const SampleSummary s = summarize({0.41, 0.38, 0.52, 0.47, 0.90});
  EXPECT_EQ(s.n, 5u);
  EXPECT_NEAR(s.mean, 0.536, 1e-12);
  EXPECT_NEAR(s.std, 0.2105469069, 1e-6);       // np.std(x, ddof=1)
  EXPECT_NEAR(s.median, 0.47, 1e-12);
  EXPECT_NEAR(s.p95, 0.8240, 1e-12);         // np.percentile(x, 95)
  const double half = 2.776445105 * 0.2105469069 / std::sqrt(5.0);
  EXPECT_NEAR(s.ci95_lo, 0.536 - half, 1e-6);
  EXPECT_NEAR(s.ci95_hi, 0.536 + half, 1e-6);
  EXPECT_DOUBLE_EQ(s.min, 0.38);
  EXPECT_DOUBLE_EQ(s.max, 0.90);
}

TEST(SummaryStats, SmallSamplesHaveUndefinedSpread) {
  const SampleSummary one = summarize({2.5});
  EXPECT_EQ(one.n, 1u);
  EXPECT_DOUBLE_EQ(one.mean, 2.5);
  EXPECT_DOUBLE_EQ(one.median, 2.5);
  EXPECT_DOUBLE_EQ(one.p95, 2.5);
  EXPECT_TRUE(std::isnan(one.std));
  EXPECT_TRUE(std::isnan(one.ci95_lo));
  const auto j = to_json(one);
  EXPECT_TRUE(j["std"].is_null());
  EXPECT_TRUE(j["ci95"][0].is_null());
  EXPECT_DOUBLE_EQ(j["mean"].get<double>(), 2.5);

  const SampleSummary none = summarize({});
  EXPECT_EQ(none.n, 0u);
  EXPECT_TRUE(to_json(none)["mean"].is_null());
}

TEST(SummaryStats, ConstantSampleHasZeroWidthInterval) {
  const SampleSummary s = summarize({1.0, 1.0, 1.0});
  EXPECT_DOUBLE_EQ(s.std, 0.0);
  EXPECT_DOUBLE_EQ(s.ci95_lo, 1.0);
  EXPECT_DOUBLE_EQ(s.ci95_hi, 1.0);
}

TEST(SummaryStats, RejectsNonFiniteValues) {
  EXPECT_THROW(summarize({1.0, std::numeric_limits<double>::quiet_NaN()}), std::invalid_argument);
  EXPECT_THROW(summarize({std::numeric_limits<double>::infinity()}), std::invalid_argument);
}

TEST(SummaryStats, NumericFiguresFlattenMetrics) {
  const auto m = nlohmann::json::parse(R"({
    "scenario": "demo", "seed": 7, "ape_rmse_m": 0.41, "failed": false, "frames": 900,
    "final_error_m": null, "switches": [{"t": 1.0}],
    "gps": {"fixes": 450, "outlier_recall": 0.95, "inner": {"x": 1.5}},
    "timing": {"wall_s": 5.1}})");
  const auto f = numeric_figures(m);
  EXPECT_EQ(f.size(), 6u);
  EXPECT_DOUBLE_EQ(f.at("ape_rmse_m"), 0.41);
  EXPECT_DOUBLE_EQ(f.at("frames"), 900.0);
  EXPECT_DOUBLE_EQ(f.at("gps.fixes"), 450.0);
  EXPECT_DOUBLE_EQ(f.at("gps.inner.x"), 1.5);
  EXPECT_DOUBLE_EQ(f.at("timing.wall_s"), 5.1);
  EXPECT_EQ(f.count("seed"), 0u);
  EXPECT_EQ(f.count("failed"), 0u);
  EXPECT_EQ(f.count("final_error_m"), 0u);
}

}  // namespace
}  // namespace afrlio::tools
