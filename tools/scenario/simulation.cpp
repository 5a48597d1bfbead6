#include "tools/scenario/simulation.hpp"

#include <stdexcept>

namespace afrlio::tools {

Simulation load_simulation(const std::filesystem::path& file, long long seed) {
  Simulation s;
  s.scenario = load_scenario(file);
  s.seed = seed >= 0 ? static_cast<std::uint64_t>(seed) : s.scenario.seed;
  try {
    s.world = std::make_unique<sim::World>(s.scenario.world);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(file.string() + ": world: " + e.what());
  }
  try {
    s.trajectory = std::make_unique<sim::Trajectory>(s.scenario.trajectory);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(file.string() + ": trajectory: " + e.what());
  }
  return s;
}

}  // namespace afrlio::tools
