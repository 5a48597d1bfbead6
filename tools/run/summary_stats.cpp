#include "tools/run/summary_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <boost/math/distributions/students_t.hpp>

namespace afrlio::tools {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void require_finite(const std::vector<double>& values) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw std::invalid_argument("summary statistics: value " + std::to_string(i) + " is " +
                                  std::to_string(values[i]) + ", not a finite number");
}

// Type 7 on an already sorted sample.
double sorted_percentile(const std::vector<double>& x, double p) {
  const double h = double(x.size() - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= x.size()) return x.back();
  return x[lo] + (h - double(lo)) * (x[lo + 1] - x[lo]);
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

void collect(const nlohmann::json& node, const std::string& prefix,
             std::map<std::string, double>& out) {
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (prefix.empty() && it.key() == "seed") continue;
    if (it->is_object()) collect(*it, key, out);
    else if (it->is_number()) {
      const double v = it->get<double>();
      if (std::isfinite(v)) out[key] = v;
    }
  }
}

}  // namespace

double percentile(std::vector<double> values, double p) {
  if (values.empty()) throw std::invalid_argument("percentile: the sample is empty");
  if (!(p >= 0.0 && p <= 1.0))
    throw std::invalid_argument("percentile: p = " + std::to_string(p) + " is outside [0, 1]");
  require_finite(values);
  std::sort(values.begin(), values.end());
  return sorted_percentile(values, p);
}

double student_t_quantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0))
    throw std::invalid_argument("student_t_quantile: p = " + std::to_string(p) +
                                " is outside (0, 1)");
  if (!(dof > 0.0) || !std::isfinite(dof))
    throw std::invalid_argument("student_t_quantile: " + std::to_string(dof) +
                                " degrees of freedom, expected a positive number");
  return boost::math::quantile(boost::math::students_t_distribution<double>(dof), p);
}

SampleSummary summarize(const std::vector<double>& values) {
  require_finite(values);
  SampleSummary s;
  s.n = values.size();
  if (values.empty()) {
    s.mean = s.std = s.median = s.p95 = s.min = s.max = s.ci95_lo = s.ci95_hi = kNaN;
    return s;
  }
  std::vector<double> x = values;
  std::sort(x.begin(), x.end());
  const double n = double(x.size());
  s.mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  s.min = x.front();
  s.max = x.back();
  s.median = sorted_percentile(x, 0.5);
  s.p95 = sorted_percentile(x, 0.95);
  if (x.size() < 2) {
    s.std = s.ci95_lo = s.ci95_hi = kNaN;
    return s;
  }
  double sq = 0.0;
  for (double v : x) sq += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(sq / (n - 1.0));
  const double half = student_t_quantile(0.975, n - 1.0) * s.std / std::sqrt(n);
  s.ci95_lo = s.mean - half;
  s.ci95_hi = s.mean + half;
  return s;
}

nlohmann::json to_json(const SampleSummary& s) {
  return {{"n", s.n},
          {"mean", number_or_null(s.mean)},
          {"std", number_or_null(s.std)},
          {"median", number_or_null(s.median)},
          {"p95", number_or_null(s.p95)},
          {"min", number_or_null(s.min)},
          {"max", number_or_null(s.max)},
          {"ci95", nlohmann::json::array({number_or_null(s.ci95_lo), number_or_null(s.ci95_hi)})}};
}

std::map<std::string, double> numeric_figures(const nlohmann::json& metrics) {
  std::map<std::string, double> out;
  if (metrics.is_object()) collect(metrics, "", out);
  return out;
}

}  // namespace afrlio::tools
