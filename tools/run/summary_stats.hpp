#pragma once
// Summary statistics of a sample of run figures (summary.json, compare.json): mean, sample
// standard deviation, median, 95th percentile and the 95% confidence interval of the mean.
//
// Conventions (the same as numpy / scipy, so the figures can be checked with them):
// - std: the sample standard deviation, divided by n - 1 (numpy's ddof=1); undefined for n < 2.
// - percentiles: linear interpolation between the order statistics x_(1) <= ... <= x_(n) at rank
//   h = (n - 1) p (Hyndman & Fan type 7, numpy's default "linear"): x_(floor h) + (h - floor h)
//   (x_(floor h + 1) - x_(floor h)), ranks counted from 0.
// - ci95: mean -+ t_{0.975, n-1} std / sqrt(n), t the Student t quantile with n - 1 degrees of
//   freedom (the interval assumes independent runs); undefined for n < 2.
// Undefined figures are NaN here and null in JSON.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace afrlio::tools {

struct SampleSummary {
  std::size_t n = 0;
  double mean = 0.0, std = 0.0, median = 0.0, p95 = 0.0, min = 0.0, max = 0.0;
  double ci95_lo = 0.0, ci95_hi = 0.0;
};

// The p-quantile (0 <= p <= 1) of `values` by linear interpolation (type 7). Throws
// std::invalid_argument for an empty sample, a non-finite value or p outside [0, 1].
double percentile(std::vector<double> values, double p);

// The p-quantile (0 < p < 1) of Student's t distribution with `dof` > 0 degrees of freedom.
double student_t_quantile(double p, double dof);

// The summary of `values`; every value must be finite (std::invalid_argument names the first
// that is not). An empty sample gives n = 0 and NaN everywhere else.
SampleSummary summarize(const std::vector<double>& values);

// {"n", "mean", "std", "median", "p95", "min", "max", "ci95": [lo, hi]}, undefined figures null.
nlohmann::json to_json(const SampleSummary& s);

// Every numeric figure of a metrics.json object, at any depth, by dotted key ("gps.rejected",
// "timing.wall_s"); booleans, strings, arrays and nulls are left out, and so is the run's "seed".
std::map<std::string, double> numeric_figures(const nlohmann::json& metrics);

}  // namespace afrlio::tools
