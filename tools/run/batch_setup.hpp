#pragma once
// What `compare` and `montecarlo` check before any run starts: the scenario (loaded, its world,
// trajectory and sensor rig built, exactly as `afrlio run` will build them), the output folder,
// and the counts. Every problem is a std::invalid_argument (or ScenarioError) naming the object
// and the value, which the commands turn into exit status 2.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/run/run_batch.hpp"

namespace afrlio::tools {

// What a batch command (`compare`, `montecarlo`) is asked: the fields both options share.
struct BatchRequest {
  std::filesystem::path program;  // the afrlio binary to spawn
  std::filesystem::path scenario;
  long long runs = 0;             // seeds, >= 1
  int jobs = 1;                   // runs at once, >= 1
  // Engine threads of each run: -1 the AFRLIO_THREADS of this process when it is set, else
  // max(1, cores / jobs); 0 every core; N > 0 N threads.
  int threads_per_run = -1;
  long long seed_base = -1;       // < 0: the scenario's seed
  std::filesystem::path out;      // empty: the command's default folder
  double duration = -1.0;         // > 0: only the first seconds of each run
  bool render = true;             // each run's images and the command's plots
  bool quiet = false;
  bool tty = false;
  const std::atomic<bool>* stop = nullptr;
};

struct CheckedScenario {
  std::string name;
  std::uint64_t seed = 0;  // the scenario's own seed
  double duration_s = 0.0;  // what each run will simulate (the scenario's, or --duration if less)
};

// Throws ScenarioError when the scenario does not load or its world, trajectory or sensors cannot
// be built; `duration_arg` > 0 shortens the runs like `run --duration`.
CheckedScenario check_scenario(const std::filesystem::path& file, double duration_arg);

// Throws std::invalid_argument("--<name> must be at least 1, not <value>").
void require_positive(const std::string& name, long long value);

// The seeds base, base + 1, ..., base + n - 1; throws std::invalid_argument on overflow.
std::vector<std::uint64_t> seed_range(std::uint64_t base, long long n);

// A request checked and resolved, before any run starts.
struct PreparedBatch {
  CheckedScenario scenario;
  std::uint64_t seed_base = 0;       // the request's, or the scenario's seed
  std::vector<std::uint64_t> seeds;  // seed_base .. seed_base + runs - 1
  std::filesystem::path out;         // created and writable
  BatchOptions options;              // for run_batch, its label `label`
};

// Checks the counts, the scenario and the output folder (runs/<scenario><default_suffix> when the
// request names none), in that order; throws like the functions above.
PreparedBatch prepare_batch(const BatchRequest& request, const std::string& default_suffix,
                            const std::string& label);

// What every batch command writes under "timing" in its JSON: {"wall_s", "jobs",
// "threads_per_run", "runs_skipped"} of the batch run from `prepared`.
nlohmann::json batch_timing_json(const PreparedBatch& prepared, const BatchOutcome& outcome);

}  // namespace afrlio::tools
