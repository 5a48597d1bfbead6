#pragma once
// `afrlio compare`: every method with the adaptive GPS and every GPS policy with AF-RLIO on the
// same seeds (compare_table.hpp), in DIR/<method>-<gps>/<seed>/, resumable; DIR/compare.md and
// DIR/compare.json.
#include <atomic>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/run/compare_table.hpp"
#include "tools/run/run_batch.hpp"

namespace afrlio::tools {

struct CompareOptions {
  std::filesystem::path program;  // the afrlio binary to spawn
  std::filesystem::path scenario;
  long long runs = 5;             // seeds per configuration, >= 1
  int jobs = 1;                   // >= 1
  long long seed_base = -1;       // < 0: the scenario's seed
  std::filesystem::path out;      // empty: runs/<scenario>-compare
  double duration = -1.0;
  bool render = true;
  bool quiet = false;
  bool tty = false;
  const std::atomic<bool>* stop = nullptr;
};

struct CompareOutcome {
  std::filesystem::path out;
  CompareHeader header;
  BatchOutcome batch;
  std::string markdown;   // empty when interrupted
  nlohmann::json json;    // null when interrupted
};

// Checks everything first (ScenarioError / std::invalid_argument before any run starts), runs the
// batch and writes compare.md (naming `images`, which the caller draws) and compare.json.
CompareOutcome run_compare(const CompareOptions& options, const std::vector<std::string>& images);

}  // namespace afrlio::tools
