#include <iostream>
#include <memory>
#include <string>

#include "tools/cli/commands.hpp"
#include "tools/scenario/simulation.hpp"
#include "tools/scenario/summary.hpp"

namespace afrlio::tools {

void register_validate(CLI::App& app, CommandResult& result) {
  auto file = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("validate", "Load and check a scenario and print what it contains");
  cmd->add_option("scenario", *file, "Scenario YAML file")->required();
  cmd->callback([file, &result] {
    try {
      // Builds the world and the trajectory too: their errors (overlapping tunnels, broken
      // meshes, impossible turns) are scenario errors as well.
      const Simulation sim = load_simulation(*file);
      std::cout << summarize(sim.scenario, sim.trajectory->length(), sim.trajectory->duration());
      result.exit_code = kExitOk;
    } catch (const ScenarioError& e) {
      std::cerr << e.what() << "\n";
      result.exit_code = kExitBadInput;
    }
  });
}

}  // namespace afrlio::tools
