// `afrlio compare SCENARIO [--runs N] [--jobs J] [--out DIR]` (../shared/spec/cli.md): every
// method and every GPS policy on the same seeds, as child processes of `afrlio run`.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "tools/cli/batch_flags.hpp"
#include "tools/cli/commands.hpp"
#include "tools/render/box_plot.hpp"
#include "tools/run/batch_summary.hpp"
#include "tools/run/compare.hpp"

namespace afrlio::tools {
namespace {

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
  auto args = std::make_shared<BatchFlags>();
  args->runs = 5;
  auto* cmd = app.add_subcommand(
      "compare", "Run every method (GPS adaptive) and every GPS policy (AF-RLIO) on the same "
                 "seeds; print the APE / RPE table and write compare.md and compare.json");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file")->required();
  cmd->add_option("--runs", args->runs, "Seeds per configuration (default 5)");
  add_batch_flags(*cmd, *args, "Output folder (default runs/<scenario>-compare)",
                  "Draw no images (runs and box plots)");
  set_batch_callback(*cmd, result, "compare", [args] {
    CompareOptions opt;
    fill_batch_request(*args, opt);
    std::vector<std::string> images;
    if (opt.render) images = {kMethodsPlot, kGpsPlot};
    const CompareOutcome out = run_compare(opt, images);
    if (report_interrupted("compare", out.batch, out.out)) return kExitFailure;
    std::cout << out.markdown;
    if (!opt.quiet)
      std::cerr << "afrlio compare: " << out.batch.runs.size() << " runs ("
                << out.batch.skipped << " already complete) in "
                << std::lround(out.batch.wall_s) << " s with " << opt.jobs << " jobs; "
                << (out.out / "compare.md").string() << "\n";
    const int exit_code = crash_status("compare", out.batch);
    if (opt.render) {
      render_box_plot(out.out / kMethodsPlot, out.header.scenario + ": APE RMSE per method",
                      groups_of(out.batch.runs, method_table_configs(), false));
      render_box_plot(out.out / kGpsPlot, out.header.scenario + ": APE RMSE per GPS policy",
                      groups_of(out.batch.runs, gps_table_configs(), true));
    }
    return exit_code;
  });
}

}  // namespace afrlio::tools
