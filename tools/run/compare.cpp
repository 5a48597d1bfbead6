#include "tools/run/compare.hpp"

#include "tools/io/atomic_write.hpp"
#include "tools/io/metrics_json.hpp"
#include "tools/run/batch_setup.hpp"

namespace afrlio::tools {

CompareOutcome run_compare(const CompareOptions& opt, const std::vector<std::string>& images) {
  require_positive("runs", opt.runs);
  require_positive("jobs", opt.jobs);
  const CheckedScenario sc = check_scenario(opt.scenario, opt.duration);
  const std::uint64_t base = opt.seed_base >= 0 ? std::uint64_t(opt.seed_base) : sc.seed;

  CompareOutcome outcome;
  outcome.header = {sc.name, seed_range(base, opt.runs), sc.duration_s};
  outcome.out = opt.out.empty() ? std::filesystem::path("runs") / (sc.name + "-compare") : opt.out;
  require_writable_folder(outcome.out);

  // Seed-major order: the first results cover every configuration.
  std::vector<RunSpec> specs;
  for (auto seed : outcome.header.seeds)
    for (const auto& c : compare_configs())
      specs.push_back({c.method, c.gps, seed, compare_run_folder(outcome.out, c, seed)});
  BatchOptions b;
  b.program = opt.program;
  b.scenario = opt.scenario;
  b.scenario_name = sc.name;
  b.duration_s = sc.duration_s;
  b.duration_arg = opt.duration;
  b.render = opt.render;
  b.jobs = opt.jobs;
  b.quiet = opt.quiet;
  b.tty = opt.tty;
  b.label = "compare";
  b.stop = opt.stop;
  outcome.batch = run_batch(specs, b);
  if (outcome.batch.interrupted) return outcome;

  outcome.markdown = compare_markdown(outcome.header, outcome.batch.runs, images);
  outcome.json = compare_json(outcome.header, outcome.batch.runs);
  outcome.json["timing"] = {{"wall_s", outcome.batch.wall_s}, {"jobs", opt.jobs},
                            {"runs_skipped", outcome.batch.skipped}};
  write_file_atomically(outcome.out / "compare.md", outcome.markdown);
  write_metrics_json(outcome.out / "compare.json", outcome.json);
  return outcome;
}

}  // namespace afrlio::tools
