#include "tools/run/batch_summary.hpp"

#include <limits>
#include <map>

namespace afrlio::tools {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json figure_or_null(const RunResult& r, const std::string& key) {
  if (!r.metrics.is_object() || !r.metrics.contains(key) || !r.metrics[key].is_number())
    return nullptr;
  return r.metrics[key];
}

}  // namespace

GroupCounts count_runs(const std::vector<RunResult>& runs) {
  GroupCounts c;
  for (const auto& r : runs) {
    ++c.runs;
    if (r.status == RunStatus::kOk) ++c.ok;
    else if (r.status == RunStatus::kDiverged) ++c.diverged;
    else ++c.crashed;
  }
  return c;
}

SampleSummary figure_summary(const std::vector<RunResult>& runs, const std::string& key) {
  std::vector<double> values;
  for (const auto& r : runs) {
    if (r.status != RunStatus::kOk) continue;
    const auto figures = numeric_figures(r.metrics);
    if (auto it = figures.find(key); it != figures.end()) values.push_back(it->second);
  }
  return summarize(values);
}

std::vector<double> figure_values(const std::vector<RunResult>& runs, const std::string& key) {
  std::vector<double> values;
  for (const auto& r : runs) {
    double v = kNaN;
    if (r.status == RunStatus::kOk) {
      const auto figures = numeric_figures(r.metrics);
      if (auto it = figures.find(key); it != figures.end()) v = it->second;
    }
    values.push_back(v);
  }
  return values;
}

nlohmann::json group_json(const std::vector<RunResult>& runs) {
  const GroupCounts c = count_runs(runs);
  std::map<std::string, std::vector<double>> ok, completed;
  for (const auto& r : runs) {
    if (r.status != RunStatus::kOk && r.status != RunStatus::kDiverged) continue;
    for (const auto& [key, v] : numeric_figures(r.metrics)) {
      completed[key].push_back(v);
      if (r.status == RunStatus::kOk) ok[key].push_back(v);
    }
  }
  auto summaries = [](const std::map<std::string, std::vector<double>>& samples) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [key, values] : samples) j[key] = to_json(summarize(values));
    return j;
  };

  nlohmann::json per_run = nlohmann::json::array();
  for (const auto& r : runs) {
    nlohmann::json j = {{"seed", r.spec.seed},
                        {"status", to_string(r.status)},
                        {"folder", r.spec.folder.string()},
                        {"ape_rmse_m", figure_or_null(r, "ape_rmse_m")},
                        {"rpe_rmse_m", figure_or_null(r, "rpe_rmse_m")}};
    j["skipped"] = r.skipped;
    j["wall_s"] = r.skipped ? nlohmann::json() : nlohmann::json(r.wall_s);
    j["cpu_s"] = r.skipped ? nlohmann::json() : nlohmann::json(r.cpu_s);
    if (!r.reason.empty()) j["reason"] = r.reason;
    per_run.push_back(j);
  }
  return {{"runs", c.runs},         {"ok", c.ok},
          {"diverged", c.diverged}, {"crashed", c.crashed},
          {"failure_rate", c.failure_rate()},
          {"figures", summaries(ok)},
          {"figures_completed", summaries(completed)},
          {"per_run", per_run}};
}

nlohmann::json statistics_conventions() {
  return {
      {"figures_over", "the runs that did not fail (failed: crashed, or metrics.json failed)"},
      {"figures_completed_over", "every run that wrote its metrics.json, diverged ones included"},
      {"std", "sample standard deviation (divided by n - 1)"},
      {"median_p95", "linear interpolation between order statistics at rank (n - 1) p "
                     "(Hyndman-Fan type 7, numpy's default)"},
      {"ci95", "mean -+ t(0.975, n - 1) std / sqrt(n), Student t quantile"},
      {"failure_rate", "(crashed + diverged) / runs"}};
}

}  // namespace afrlio::tools
