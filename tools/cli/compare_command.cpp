// `afrlio compare SCENARIO [--runs N] [--jobs J] [--out DIR]` (../shared/spec/cli.md): every
// method and every GPS policy on the same seeds, as child processes of `afrlio run`.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "tools/cli/commands.hpp"
#include "tools/render/box_plot.hpp"
#include "tools/run/batch_summary.hpp"
#include "tools/run/compare.hpp"
#include "tools/run/process_pool.hpp"
#include "tools/scenario/loader.hpp"

namespace afrlio::tools {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_compare_signal(int) { g_stop.store(true); }

constexpr const char* kMethodsPlot = "ape_methods.png";
constexpr const char* kGpsPlot = "ape_gps.png";

BoxGroups groups_of(const std::vector<RunResult>& runs, const std::vector<CompareConfig>& configs,
                    bool gps_table) {
  BoxGroups g;
  for (const auto& c : configs)
    g.emplace_back(column_title(c, gps_table), figure_values(runs_of(runs, c), "ape_rmse_m"));
  return g;
}

}  // namespace

void register_compare(CLI::App& app, CommandResult& result) {
  struct Args {
    std::string scenario, out;
    long long runs = 5, seed_base = -1;
    int jobs = int(std::max(1u, std::thread::hardware_concurrency()));
    double duration = -1.0;
    bool no_render = false, quiet = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "compare", "Run every method (GPS adaptive) and every GPS policy (AF-RLIO) on the same "
                 "seeds; print the APE / RPE table and write compare.md and compare.json");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file")->required();
  cmd->add_option("--runs", args->runs, "Seeds per configuration (default 5)");
  cmd->add_option("--jobs", args->jobs, "Runs at once (default: the number of cores)");
  cmd->add_option("--seed-base", args->seed_base, "First seed (default: the scenario's seed)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", args->out, "Output folder (default runs/<scenario>-compare)");
  cmd->add_option("--duration", args->duration, "Only the first S seconds of each run")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--no-render", args->no_render, "Draw no images (runs and box plots)");
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args, &result] {
    CompareOptions opt;
    opt.scenario = args->scenario;
    opt.runs = args->runs;
    opt.jobs = args->jobs;
    opt.seed_base = args->seed_base;
    opt.out = args->out;
    opt.duration = args->duration;
    opt.render = !args->no_render;
    opt.quiet = args->quiet;
    opt.tty = isatty(STDERR_FILENO) != 0;
    opt.stop = &g_stop;
    std::signal(SIGINT, on_compare_signal);
    std::signal(SIGTERM, on_compare_signal);
    try {
      opt.program = self_executable();
      std::vector<std::string> images;
      if (opt.render) images = {kMethodsPlot, kGpsPlot};
      const CompareOutcome out = run_compare(opt, images);
      if (out.batch.interrupted) {
        std::cerr << "afrlio compare: interrupted; the unfinished runs in " << out.out.string()
                  << " are marked INCOMPLETE: rerun the same command to resume\n";
        result.exit_code = kExitFailure;
        return;
      }
      std::cout << out.markdown;
      if (!opt.quiet)
        std::cerr << "afrlio compare: " << out.batch.runs.size() << " runs ("
                  << out.batch.skipped << " already complete) in "
                  << std::lround(out.batch.wall_s) << " s with " << opt.jobs << " jobs; " << (out.out / "compare.md").string()
                  << "\n";
      result.exit_code = kExitOk;
      const GroupCounts c = count_runs(out.batch.runs);
      if (c.crashed == c.runs) {
        std::cerr << "afrlio compare: every run crashed (first: " << out.batch.runs.front().reason
                  << ")\n";
        result.exit_code = kExitFailure;
      }
      if (opt.render) {
        render_box_plot(out.out / kMethodsPlot, out.header.scenario + ": APE RMSE per method",
                        groups_of(out.batch.runs, method_table_configs(), false));
        render_box_plot(out.out / kGpsPlot, out.header.scenario + ": APE RMSE per GPS policy",
                        groups_of(out.batch.runs, gps_table_configs(), true));
      }
    } catch (const ScenarioError& e) {
      std::cerr << e.what() << "\n";
      result.exit_code = kExitBadInput;
    } catch (const std::invalid_argument& e) {
      std::cerr << "afrlio compare: " << e.what() << "\n";
      result.exit_code = kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "afrlio compare: " << e.what() << "\n";
      result.exit_code = kExitFailure;
    }
  });
}

}  // namespace afrlio::tools
