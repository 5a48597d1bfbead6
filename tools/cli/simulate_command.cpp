#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "sim/bridge.hpp"
#include "tools/cli/commands.hpp"
#include "tools/dataset/dataset_writer.hpp"
#include "tools/scenario/simulation.hpp"

namespace afrlio::tools {

void register_simulate(CLI::App& app, CommandResult& result) {
  struct Args {
    std::string scenario, out;
    long long seed = -1;
    double duration = -1.0;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("simulate", "Simulate the sensors and write them as a dataset "
                                             "(PCD clouds, CSV streams, TUM ground truth)");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file")->required();
  cmd->add_option("--out", args->out, "Dataset folder")->required();
  cmd->add_option("--seed", args->seed, "Seed (overrides the scenario's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--duration", args->duration, "Only the first S seconds")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args, &result] {
    Simulation sim;
    try {
      sim = load_simulation(args->scenario, args->seed);
    } catch (const ScenarioError& e) {
      std::cerr << e.what() << "\n";
      result.exit_code = kExitBadInput;
      return;
    }
    const double duration =
        args->duration > 0 ? std::min(args->duration, sim.scenario.duration) : sim.scenario.duration;
    const auto wall0 = std::chrono::steady_clock::now();
    try {
      sim::Bridge bridge(*sim.world, *sim.trajectory, sim.scenario.sensors, sim.seed, duration);
      DatasetWriter writer(args->out, bridge.rig(), sim.scenario.name, sim.seed);
      sim::SensorEvent event;
      double last_report = 0.0;
      while (bridge.next(event)) {
        const auto body = sim.trajectory->at(event.t);
        writer.write(event, body);
        if (!args->quiet && event.t - last_report >= 10.0) {
          last_report = event.t;
          std::cerr << "simulate: " << static_cast<int>(event.t) << " / "
                    << static_cast<int>(duration) << " s\n";
        }
      }
      writer.finish(duration);
    } catch (const std::exception& e) {
      std::cerr << "afrlio simulate: " << e.what() << "\n";
      result.exit_code = kExitFailure;
      return;
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (!args->quiet)
      std::cerr << "simulate: " << duration << " s simulated in " << wall << " s wall ("
                << duration / wall << " x real time)\n";
    result.exit_code = kExitOk;
  });
}

}  // namespace afrlio::tools
