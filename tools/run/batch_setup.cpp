#include "tools/run/batch_setup.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "sim/bridge.hpp"
#include "tools/scenario/simulation.hpp"

namespace afrlio::tools {

CheckedScenario check_scenario(const std::filesystem::path& file, double duration_arg) {
  Simulation sim = load_simulation(file);
  CheckedScenario c;
  c.name = sim.scenario.name;
  c.seed = sim.seed;
  c.duration_s = duration_arg > 0 ? std::min(duration_arg, sim.scenario.duration)
                                  : sim.scenario.duration;
  try {
    // The sensor rig as the runs will build it (it checks the sensor configuration).
    sim::Bridge bridge(*sim.world, *sim.trajectory, sim.scenario.sensors, sim.seed, c.duration_s);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(file.string() + ": sensors: " + e.what());
  }
  return c;
}

void require_positive(const std::string& name, long long value) {
  if (value < 1)
    throw std::invalid_argument("--" + name + " must be at least 1, not " +
                                std::to_string(value));
}

std::vector<std::uint64_t> seed_range(std::uint64_t base, long long n) {
  require_positive("runs", n);
  // `afrlio run --seed` takes a long long.
  if (base > std::uint64_t(std::numeric_limits<long long>::max()) - std::uint64_t(n - 1))
    throw std::invalid_argument("--seed-base " + std::to_string(base) + " + --runs " +
                                std::to_string(n) + " overflows the seed range");
  std::vector<std::uint64_t> seeds;
  for (long long i = 0; i < n; ++i) seeds.push_back(base + std::uint64_t(i));
  return seeds;
}

PreparedBatch prepare_batch(const BatchRequest& r, const std::string& default_suffix,
                            const std::string& label) {
  require_positive("runs", r.runs);
  require_positive("jobs", r.jobs);
  PreparedBatch p;
  p.scenario = check_scenario(r.scenario, r.duration);
  p.seed_base = r.seed_base >= 0 ? std::uint64_t(r.seed_base) : p.scenario.seed;
  p.seeds = seed_range(p.seed_base, r.runs);
  p.out = r.out.empty() ? std::filesystem::path("runs") / (p.scenario.name + default_suffix) : r.out;
  require_writable_folder(p.out);

  BatchOptions& b = p.options;
  b.program = r.program;
  b.scenario = r.scenario;
  b.scenario_name = p.scenario.name;
  b.duration_s = p.scenario.duration_s;
  b.duration_arg = r.duration;
  b.render = r.render;
  b.jobs = r.jobs;
  const char* env = std::getenv(kThreadsVariable);
  b.threads_per_run = r.threads_per_run >= 0 ? r.threads_per_run
                      : env && *env          ? engine_threads_from_environment()
                                             : threads_per_run(r.jobs);
  b.quiet = r.quiet;
  b.tty = r.tty;
  b.label = label;
  b.stop = r.stop;
  return p;
}

nlohmann::json batch_timing_json(const PreparedBatch& p, const BatchOutcome& outcome) {
  return {{"wall_s", outcome.wall_s},
          {"jobs", p.options.jobs},
          {"threads_per_run", p.options.threads_per_run},
          {"runs_skipped", outcome.skipped}};
}

}  // namespace afrlio::tools
