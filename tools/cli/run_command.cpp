#include <atomic>
#include <csignal>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "tools/cli/commands.hpp"
#include "tools/render/render_run.hpp"
#include "tools/run/run_pipeline.hpp"
#include "tools/scenario/loader.hpp"

namespace afrlio::tools {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

}  // namespace

void register_run(CLI::App& app, CommandResult& result) {
  struct Args {
    std::string scenario, method = "afrlio", gps = "adaptive", out;
    long long seed = -1;
    double duration = -1.0;
    bool no_render = false, quiet = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("run", "Simulate a scenario, feed every sensor to the fusion "
                                        "library and write a run folder");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file")->required();
  add_method_and_gps_flags(*cmd, args->method, args->gps);
  cmd->add_option("--seed", args->seed, "Seed (overrides the scenario's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", args->out, "Run folder (default runs/<scenario>-<method>-<gps>-<seed>)");
  cmd->add_option("--duration", args->duration, "Only the first S seconds of the scenario")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--no-render", args->no_render, "Do not draw the images");
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args, &result] {
    RunOptions opt;
    opt.scenario = args->scenario;
    parse_method(args->method, opt.method);
    parse_gps_policy(args->gps, opt.gps);
    opt.seed = args->seed;
    opt.out = args->out;
    opt.render = !args->no_render;
    opt.quiet = args->quiet;
    opt.duration = args->duration;
    opt.stop = &g_stop;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    try {
      const RunOutcome out = run_scenario(opt);
      if (out.interrupted) {
        std::cerr << "afrlio run: interrupted; " << out.folder.string()
                  << " is marked INCOMPLETE\n";
        result.exit_code = kExitFailure;
        return;
      }
      if (opt.render) render_run(out.folder);
      const auto& m = out.metrics;
      // Numbers to the digits that mean something here; null stays null (metrics.json keeps all).
      auto fixed = [](const nlohmann::json& v, int digits) {
        if (!v.is_number()) return v.dump();
        std::ostringstream os;
        os << std::fixed << std::setprecision(digits) << v.get<double>();
        return os.str();
      };
      if (!opt.quiet)
        std::cerr << "afrlio run: " << out.folder.string() << ": APE " << fixed(m["ape_rmse_m"], 3)
                  << " m, RPE " << fixed(m["rpe_rmse_m"], 3) << " m, "
                  << fixed(m["timing"]["realtime_factor"], 1) << " x real time\n";
      result.exit_code = kExitOk;
    } catch (const ScenarioError& e) {
      std::cerr << e.what() << "\n";
      result.exit_code = kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "afrlio run: " << e.what() << "\n";
      result.exit_code = kExitFailure;
    }
  });
}

}  // namespace afrlio::tools
