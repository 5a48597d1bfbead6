#pragma once
// A loaded scenario with its world and ground-truth trajectory built: everything a simulation
// needs. World and trajectory errors become ScenarioErrors naming the file and the object.
#include <filesystem>
#include <memory>

#include "sim/trajectory.hpp"
#include "sim/world.hpp"
#include "tools/scenario/loader.hpp"

namespace afrlio::tools {

struct Simulation {
  Scenario scenario;
  std::unique_ptr<sim::World> world;
  std::unique_ptr<sim::Trajectory> trajectory;
  std::uint64_t seed = 0;  // the scenario's, or the command line's
};

// seed < 0: the scenario's seed.
Simulation load_simulation(const std::filesystem::path& file, long long seed = -1);

}  // namespace afrlio::tools
