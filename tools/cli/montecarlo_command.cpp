// `afrlio montecarlo SCENARIO --runs N [--jobs J] [--method M] [--gps G] [--seed-base S]
// [--out DIR]` (../shared/spec/cli.md): N runs of `afrlio run` as child processes, J at a time.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "tools/cli/commands.hpp"
#include "tools/render/box_plot.hpp"
#include "tools/run/batch_summary.hpp"
#include "tools/run/montecarlo.hpp"
#include "tools/run/process_pool.hpp"
#include "tools/scenario/loader.hpp"

namespace afrlio::tools {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_montecarlo_signal(int) { g_stop.store(true); }

int default_jobs() { return int(std::max(1u, std::thread::hardware_concurrency())); }

}  // namespace

void register_montecarlo(CLI::App& app, CommandResult& result) {
  struct Args {
    std::string scenario, method = "afrlio", gps = "adaptive", out;
    long long runs = 0, seed_base = -1;
    int jobs = default_jobs();
    double duration = -1.0;
    bool no_render = false, quiet = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "montecarlo", "N runs with seeds S..S+N-1 in parallel, one run folder each (DIR/<seed>/) "
                    "and DIR/summary.json; a rerun into the same DIR skips the complete runs");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file")->required();
  cmd->add_option("--runs", args->runs, "Number of runs (seeds)")->required();
  cmd->add_option("--jobs", args->jobs, "Runs at once (default: the number of cores)");
  cmd->add_option("--method", args->method, "afrlio | lio | rio | lrio (default afrlio)")
      ->check(CLI::IsMember({"afrlio", "lio", "rio", "lrio"}));
  cmd->add_option("--gps", args->gps, "adaptive | threshold | constant | off (default adaptive)")
      ->check(CLI::IsMember({"adaptive", "threshold", "constant", "off"}));
  cmd->add_option("--seed-base", args->seed_base, "First seed (default: the scenario's seed)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", args->out, "Output folder (default runs/<scenario>-montecarlo-<method>-<gps>)");
  cmd->add_option("--duration", args->duration, "Only the first S seconds of each run")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--no-render", args->no_render, "Draw no images (runs and box plot)");
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args, &result] {
    MonteCarloOptions opt;
    opt.scenario = args->scenario;
    opt.method = args->method;
    opt.gps = args->gps;
    opt.runs = args->runs;
    opt.jobs = args->jobs;
    opt.seed_base = args->seed_base;
    opt.out = args->out;
    opt.duration = args->duration;
    opt.render = !args->no_render;
    opt.quiet = args->quiet;
    opt.tty = isatty(STDERR_FILENO) != 0;
    opt.stop = &g_stop;
    std::signal(SIGINT, on_montecarlo_signal);
    std::signal(SIGTERM, on_montecarlo_signal);
    try {
      opt.program = self_executable();
      const MonteCarloOutcome out = run_montecarlo(opt);
      if (out.batch.interrupted) {
        std::cerr << "afrlio montecarlo: interrupted; the unfinished runs in " << out.out.string()
                  << " are marked INCOMPLETE: rerun the same command to resume\n";
        result.exit_code = kExitFailure;
        return;
      }
      std::cout << montecarlo_markdown(out.summary);
      const auto& t = out.summary["timing"];
      if (!opt.quiet) {
        auto num = [](const nlohmann::json& v) {
          char buf[32];
          std::snprintf(buf, sizeof buf, "%.2f", v.is_number() ? v.get<double>() : 0.0);
          return v.is_number() ? std::string(buf) : std::string("n/a");
        };
        std::cerr << "afrlio montecarlo: " << t["runs_started"].dump() << " runs ("
                  << t["runs_skipped"].dump() << " already complete) in " << num(t["wall_s"])
                  << " s with " << opt.jobs << " jobs: " << num(t["runs_per_minute"])
                  << " runs/min, " << num(t["run_wall_s_mean"]) << " s wall and "
                  << num(t["run_cpu_s_mean"]) << " s CPU per run; "
                  << (out.out / "summary.json").string() << "\n";
      }
      result.exit_code = kExitOk;
      const GroupCounts c = count_runs(out.batch.runs);
      if (c.crashed == c.runs) {
        std::cerr << "afrlio montecarlo: every run crashed (first: "
                  << out.batch.runs.front().reason << ")\n";
        result.exit_code = kExitFailure;
      }
      if (opt.render) {
        const std::string label = opt.method + " / " + opt.gps;
        render_box_plot(out.out / "ape_box.png",
                        out.summary.value("scenario", "") + ": APE RMSE over " +
                            std::to_string(c.runs) + " seeds",
                        {{label, figure_values(out.batch.runs, "ape_rmse_m")}});
      }
    } catch (const ScenarioError& e) {
      std::cerr << e.what() << "\n";
      result.exit_code = kExitBadInput;
    } catch (const std::invalid_argument& e) {
      std::cerr << "afrlio montecarlo: " << e.what() << "\n";
      result.exit_code = kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "afrlio montecarlo: " << e.what() << "\n";
      result.exit_code = kExitFailure;
    }
  });
}

}  // namespace afrlio::tools
