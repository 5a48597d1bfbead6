#include "tools/run/compare.hpp"

#include "tools/io/atomic_write.hpp"
#include "tools/io/metrics_json.hpp"
#include "tools/run/batch_setup.hpp"

namespace afrlio::tools {

CompareOutcome run_compare(const CompareOptions& opt, const std::vector<std::string>& images) {
  const PreparedBatch p = prepare_batch(opt, "-compare", "compare");
  CompareOutcome outcome;
  outcome.header = {p.scenario.name, p.seeds, p.scenario.duration_s};
  outcome.out = p.out;

  // Seed-major order: the first results cover every configuration.
  std::vector<RunSpec> specs;
  for (auto seed : outcome.header.seeds)
    for (const auto& c : compare_configs())
      specs.push_back({c.method, c.gps, seed, compare_run_folder(outcome.out, c, seed)});
  outcome.batch = run_batch(specs, p.options);
  if (outcome.batch.interrupted) return outcome;

  outcome.markdown = compare_markdown(outcome.header, outcome.batch.runs, images);
  outcome.json = compare_json(outcome.header, outcome.batch.runs);
  outcome.json["timing"] = batch_timing_json(p, outcome.batch);
  write_file_atomically(outcome.out / "compare.md", outcome.markdown);
  write_metrics_json(outcome.out / "compare.json", outcome.json);
  return outcome;
}

}  // namespace afrlio::tools
