#pragma once
// The statistics of a group of runs (one method and GPS policy over many seeds): summary.json of
// `montecarlo` (../shared/spec/outputs.md) and each configuration of compare.json.
//
// Failure: a run fails when its child process did not finish cleanly (non-zero exit, killed by a
// signal, folder left incomplete: "crashed") or when its metrics.json says "failed": true (the
// estimator diverged, run_metrics.hpp). failure_rate = failed runs / runs. The figures are the
// statistics (summary_stats.hpp) over the runs that did not fail, so that one divergence shows in
// the failure rate instead of swamping the mean.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/run/run_batch.hpp"
#include "tools/run/summary_stats.hpp"

namespace afrlio::tools {

struct GroupCounts {
  std::size_t runs = 0, ok = 0, diverged = 0, crashed = 0;
  double failure_rate() const {
    return runs ? double(diverged + crashed) / double(runs) : 0.0;
  }
};

GroupCounts count_runs(const std::vector<RunResult>& runs);

// The summary of one figure (a dotted key of metrics.json) over the runs that did not fail.
SampleSummary figure_summary(const std::vector<RunResult>& runs, const std::string& key);

// One value per run for a box plot: the figure, NaN for a failed run or a missing figure.
std::vector<double> figure_values(const std::vector<RunResult>& runs, const std::string& key);

// {"runs", "ok", "diverged", "crashed", "failure_rate", "figures": {key: to_json(summary)},
//  "figures_completed": the same over every run with metrics (diverged ones too),
//  "per_run": [{"seed", "status", "folder", "ape_rmse_m", "rpe_rmse_m", "skipped", "wall_s",
//  "cpu_s", "reason"}]}: every
// numeric figure found in the metrics of the runs that did not fail.
nlohmann::json group_json(const std::vector<RunResult>& runs);

// The conventions, written into the JSON files beside the figures.
nlohmann::json statistics_conventions();

}  // namespace afrlio::tools
