// `afrlio montecarlo SCENARIO --runs N [--jobs J] [--method M] [--gps G] [--seed-base S]
// [--out DIR]` (../shared/spec/cli.md): N runs of `afrlio run` as child processes, J at a time.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "tools/cli/batch_flags.hpp"
#include "tools/cli/commands.hpp"
#include "tools/render/box_plot.hpp"
#include "tools/run/batch_summary.hpp"
#include "tools/run/montecarlo.hpp"

namespace afrlio::tools {

void register_montecarlo(CLI::App& app, CommandResult& result) {
  struct Args : BatchFlags {
    std::string method = "afrlio", gps = "adaptive";
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "montecarlo", "N runs with seeds S..S+N-1 in parallel, one run folder each (DIR/<seed>/) "
                    "and DIR/summary.json; a rerun into the same DIR skips the complete runs");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file")->required();
  cmd->add_option("--runs", args->runs, "Number of runs (seeds)")->required();
  add_method_and_gps_flags(*cmd, args->method, args->gps);
  add_batch_flags(*cmd, *args, "Output folder (default runs/<scenario>-montecarlo-<method>-<gps>)",
                  "Draw no images (runs and box plot)");
  set_batch_callback(*cmd, result, "montecarlo", [args] {
    MonteCarloOptions opt;
    fill_batch_request(*args, opt);
    opt.method = args->method;
    opt.gps = args->gps;
    const MonteCarloOutcome out = run_montecarlo(opt);
    if (report_interrupted("montecarlo", out.batch, out.out)) return kExitFailure;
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
                << " s with " << opt.jobs << " jobs of " << t["threads_per_run"].dump()
                << " engine threads: " << num(t["runs_per_minute"]) << " runs/min, "
                << num(t["run_wall_s_mean"]) << " s wall and " << num(t["run_cpu_s_mean"])
                << " s CPU per run; " << (out.out / "summary.json").string() << "\n";
    }
    const int exit_code = crash_status("montecarlo", out.batch);
    if (opt.render) {
      const std::string label = opt.method + " / " + opt.gps;
      render_box_plot(out.out / "ape_box.png",
                      out.summary.value("scenario", "") + ": APE RMSE over " +
                          std::to_string(out.batch.runs.size()) + " seeds",
                      {{label, figure_values(out.batch.runs, "ape_rmse_m")}});
    }
    return exit_code;
  });
}

}  // namespace afrlio::tools
