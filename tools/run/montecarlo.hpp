#pragma once
// `afrlio montecarlo`: N runs of one method and GPS policy with seeds S..S+N-1 in DIR/<seed>/,
// resumable, and DIR/summary.json (../shared/spec/outputs.md, batch_summary.hpp).
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/run/run_batch.hpp"

namespace afrlio::tools {

struct MonteCarloOptions {
  std::filesystem::path program;  // the afrlio binary to spawn
  std::filesystem::path scenario;
  std::string method = "afrlio", gps = "adaptive";
  long long runs = 0;             // >= 1
  int jobs = 1;                   // >= 1
  long long seed_base = -1;       // < 0: the scenario's seed
  std::filesystem::path out;      // empty: runs/<scenario>-montecarlo-<method>-<gps>
  double duration = -1.0;         // > 0: only the first seconds of each run
  bool render = true;             // each run's images and the box plot
  bool quiet = false;
  bool tty = false;
  const std::atomic<bool>* stop = nullptr;
};

struct MonteCarloOutcome {
  std::filesystem::path out;
  BatchOutcome batch;
  nlohmann::json summary;  // null when interrupted (no summary.json is written then)
};

// Checks everything first (bad input throws ScenarioError or std::invalid_argument before any
// run starts), runs the batch and writes summary.json (not when interrupted).
MonteCarloOutcome run_montecarlo(const MonteCarloOptions& options);

// A Markdown table of the main figures of a summary (stdout of the command).
std::string montecarlo_markdown(const nlohmann::json& summary);

}  // namespace afrlio::tools
