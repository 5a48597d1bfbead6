#include "tools/run/montecarlo.hpp"

#include <sstream>
#include <stdexcept>

#include "tools/io/metrics_json.hpp"
#include "tools/run/batch_setup.hpp"
#include "tools/run/batch_summary.hpp"
#include "tools/run/compare_table.hpp"

namespace afrlio::tools {
namespace {

std::string cell(const nlohmann::json& v) {
  return v.is_number() ? table_number(v.get<double>()) : std::string("n/a");
}

}  // namespace

MonteCarloOutcome run_montecarlo(const MonteCarloOptions& opt) {
  const PreparedBatch p =
      prepare_batch(opt, "-montecarlo-" + opt.method + "-" + opt.gps, "montecarlo");
  const CheckedScenario& sc = p.scenario;
  const std::uint64_t base = p.seed_base;

  MonteCarloOutcome outcome;
  outcome.out = p.out;
  std::vector<RunSpec> specs;
  for (auto s : p.seeds) specs.push_back({opt.method, opt.gps, s, outcome.out / std::to_string(s)});
  outcome.batch = run_batch(specs, p.options);
  if (outcome.batch.interrupted) return outcome;

  const auto& batch = outcome.batch;
  double run_wall = 0.0, run_cpu = 0.0;
  std::size_t ran = 0;
  for (const auto& r : batch.runs)
    if (!r.skipped) run_wall += r.wall_s, run_cpu += r.cpu_s, ++ran;
  nlohmann::json s = {{"scenario", sc.name},
                      {"method", opt.method},
                      {"gps", opt.gps},
                      {"seed_base", base},
                      {"duration_s", sc.duration_s}};
  s.update(group_json(batch.runs));
  s["statistics"] = statistics_conventions();
  nlohmann::json& timing = s["timing"] = batch_timing_json(p, batch);
  timing["runs_started"] = ran;
  timing["run_wall_s_mean"] = ran ? finite_or_null(run_wall / double(ran)) : nullptr;
  timing["run_cpu_s_mean"] = ran ? finite_or_null(run_cpu / double(ran)) : nullptr;
  timing["runs_per_minute"] =
      ran && batch.wall_s > 0 ? finite_or_null(60.0 * double(ran) / batch.wall_s) : nullptr;
  write_metrics_json(outcome.out / "summary.json", s);
  outcome.summary = s;
  return outcome;
}

std::string montecarlo_markdown(const nlohmann::json& s) {
  std::ostringstream md;
  md << "# afrlio montecarlo: " << s.value("scenario", "") << ", " << s.value("method", "")
     << " / " << s.value("gps", "") << "\n\n"
     << s.value("runs", 0) << " runs from seed " << s.value("seed_base", 0) << ": "
     << s.value("ok", 0) << " ok, " << s.value("diverged", 0) << " diverged, "
     << s.value("crashed", 0) << " crashed (failure rate "
     << table_number(s.value("failure_rate", 0.0)) << ").";
  // With no successful run, the figures of the diverged ones are still worth a look.
  const bool none_ok = s.value("ok", 0) == 0 && s.contains("figures_completed");
  const auto& figures = none_ok ? s.at("figures_completed") : s.at("figures");
  md << (none_ok ? " No run succeeded: figures over every run that finished, diverged ones "
                   "included (summary.json: figures_completed).\n\n"
                 : " Figures over the runs that did not fail.\n\n")
     << "| figure | n | mean | std | median | p95 | 95% CI of the mean |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const char* key : {"ape_rmse_m", "rpe_rmse_m", "final_error_m", "max_error_m",
                          "distance_m", "timing.realtime_factor"}) {
    if (!figures.contains(key)) continue;
    const auto& f = figures.at(key);
    md << "| " << key << " | " << f.value("n", 0) << " | " << cell(f["mean"]) << " | "
       << cell(f["std"]) << " | " << cell(f["median"]) << " | " << cell(f["p95"]) << " | ";
    if (f["ci95"][0].is_number())
      md << "[" << cell(f["ci95"][0]) << ", " << cell(f["ci95"][1]) << "]";
    else
      md << "n/a";
    md << " |\n";
  }
  std::size_t listed = 0;
  for (const auto& r : s.at("per_run")) {
    if (r.value("status", "") == "ok") continue;
    if (listed++ == 0) md << "\nFailed runs:\n\n";
    if (listed > 10) {
      md << "- ...\n";
      break;
    }
    md << "- seed " << r["seed"].dump() << ": " << r.value("status", "") << ": "
       << r.value("reason", "") << "\n";
  }
  return md.str();
}

}  // namespace afrlio::tools
