#pragma once
// `afrlio run`: world, sensors and fusion in one process. The fusion library is fed measurements
// only; truth goes to the evaluator beside it (truth_metrics.hpp).
#include <atomic>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "fusion/backend_config.hpp"
#include "fusion/odometry.hpp"

namespace afrlio::tools {

struct RunOptions {
  std::filesystem::path scenario;
  fusion::Method method = fusion::Method::kAfrlio;
  fusion::GpsPolicy gps = fusion::GpsPolicy::kAdaptive;
  long long seed = -1;               // < 0: the scenario's
  std::filesystem::path out;         // empty: runs/<scenario>-<method>-<gps>-<seed>
  bool render = true;
  bool quiet = false;
  double duration = -1.0;            // > 0: only the first seconds (tests, short regressions)
  const std::atomic<bool>* stop = nullptr;  // set (by a signal handler) to interrupt
};

struct RunOutcome {
  std::filesystem::path folder;
  nlohmann::json metrics;
  bool interrupted = false;
};

const char* method_name(fusion::Method method);
const char* gps_policy_name(fusion::GpsPolicy policy);
bool parse_method(const std::string& text, fusion::Method& method);
bool parse_gps_policy(const std::string& text, fusion::GpsPolicy& policy);

// Throws ScenarioError for a bad scenario (before anything is simulated) and std::runtime_error
// when the folder cannot be written.
RunOutcome run_scenario(const RunOptions& options);

}  // namespace afrlio::tools
