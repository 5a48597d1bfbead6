#pragma once
// What `compare` and `montecarlo` check before any run starts: the scenario (loaded, its world,
// trajectory and sensor rig built, exactly as `afrlio run` will build them), the output folder,
// and the counts. Every problem is a std::invalid_argument (or ScenarioError) naming the object
// and the value, which the commands turn into exit status 2.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace afrlio::tools {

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

}  // namespace afrlio::tools
