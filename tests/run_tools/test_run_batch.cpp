// Batches of runs (tools/run/run_batch.hpp, batch_summary.hpp, montecarlo.hpp) against the
// stand-in `afrlio run` of fake_run.hpp: statuses, resume, mismatched folders, summary.json.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "tests/run_tools/fake_run.hpp"
#include "tests/temp_dir.hpp"
#include "tools/run/batch_setup.hpp"
#include "tools/run/batch_summary.hpp"
#include "tools/run/montecarlo.hpp"
#include "tools/run/run_batch.hpp"
#include "tools/run/run_folder.hpp"
#include "tools/scenario/loader.hpp"
#include "tools/scenario/simulation.hpp"

namespace afrlio::tools {
namespace {

using test_support::TempDir;

const std::filesystem::path kDemo = std::filesystem::path(AFRLIO_SOURCE_DIR) / "scenarios/demo.yaml";

struct Fixture {
  TempDir dir;
  std::filesystem::path program;
  BatchOptions opt;
  explicit Fixture(const std::string& name) : dir(name), program(write_fake_run(dir.path())) {
    opt.program = program;
    opt.scenario = kDemo;
    opt.scenario_name = "demo";
    opt.duration_s = 60.0;
    opt.jobs = 2;
    opt.quiet = true;
  }
  std::vector<RunSpec> specs(const std::vector<std::uint64_t>& seeds,
                             const std::string& method = "afrlio") const {
    std::vector<RunSpec> s;
    for (auto seed : seeds)
      s.push_back({method, "adaptive", seed, dir.path() / "out" / std::to_string(seed)});
    return s;
  }
  int calls() const { return count_lines(dir.path() / "calls"); }
};

std::string threads_of(const std::filesystem::path& folder) {
  std::ifstream in(folder / "threads");
  std::string line;
  std::getline(in, line);
  return line;
}

TEST(RunBatch, TheEngineThreadsComeFromTheEnvironment) {
  ::unsetenv(kThreadsVariable);
  EXPECT_EQ(engine_threads_from_environment(), 0);
  ::setenv(kThreadsVariable, "1", 1);
  EXPECT_EQ(engine_threads_from_environment(), 1);
  EXPECT_EQ(load_simulation(kDemo).world->threads(), 1);
  for (const char* bad : {"two", "-1", "1.5", "3x", "99999"}) {
    ::setenv(kThreadsVariable, bad, 1);
    EXPECT_THROW(engine_threads_from_environment(), std::invalid_argument) << bad;
  }
  ::unsetenv(kThreadsVariable);
}

TEST(RunBatch, EachRunGetsItsShareOfTheCores) {
  EXPECT_EQ(threads_per_run(1), std::max(1, int(std::thread::hardware_concurrency())));
  EXPECT_EQ(threads_per_run(2), std::max(1, int(std::thread::hardware_concurrency()) / 2));
  EXPECT_EQ(threads_per_run(1000), 1);
  Fixture f("batch_threads");
  f.opt.jobs = 2;
  auto out = run_batch(f.specs({1, 2}), f.opt);
  for (const auto& r : out.runs)
    EXPECT_EQ(threads_of(r.spec.folder), std::to_string(threads_per_run(2)));
  Fixture g("batch_threads_set");
  g.opt.threads_per_run = 3;
  out = run_batch(g.specs({1}), g.opt);
  EXPECT_EQ(threads_of(out.runs[0].spec.folder), "3");
  g.opt.threads_per_run = 0;  // every core
  out = run_batch(g.specs({2}), g.opt);
  EXPECT_EQ(threads_of(out.runs[0].spec.folder), "0");
}

// Quiet, unrendered Monte Carlo options over the stand-in run, writing into dir/mc.
MonteCarloOptions fake_montecarlo(const TempDir& dir, long long runs) {
  MonteCarloOptions opt;
  opt.program = write_fake_run(dir.path());
  opt.scenario = kDemo;
  opt.runs = runs;
  opt.jobs = 2;
  opt.out = dir.path() / "mc";
  opt.quiet = true;
  opt.render = false;
  return opt;
}

TEST(MonteCarlo, AThreadCountInTheEnvironmentReachesTheRuns) {
  TempDir dir("mc_threads_env");
  MonteCarloOptions opt = fake_montecarlo(dir, 1);
  ::setenv(kThreadsVariable, "0", 1);
  auto out = run_montecarlo(opt);
  ::unsetenv(kThreadsVariable);
  EXPECT_EQ(threads_of(opt.out / std::to_string(out.batch.runs[0].spec.seed)), "0");
  EXPECT_EQ(out.summary["timing"]["threads_per_run"], 0);
  opt.out = dir.path() / "mc2";
  out = run_montecarlo(opt);
  EXPECT_EQ(out.summary["timing"]["threads_per_run"], threads_per_run(2));
}

TEST(RunBatch, RunsEverySeedAndReadsItsMetrics) {
  Fixture f("batch_all");
  const auto out = run_batch(f.specs({1, 2, 3, 4}), f.opt);
  ASSERT_EQ(out.runs.size(), 4u);
  EXPECT_FALSE(out.interrupted);
  EXPECT_EQ(out.skipped, 0u);
  EXPECT_EQ(f.calls(), 4);
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& r = out.runs[i];
    EXPECT_EQ(r.status, RunStatus::kOk) << r.reason;
    EXPECT_TRUE(r.reason.empty()) << r.reason;  // summary.json writes a reason only for failures
    EXPECT_EQ(r.spec.seed, i + 1);  // spec order, whatever the completion order
    EXPECT_DOUBLE_EQ(r.metrics["ape_rmse_m"].get<double>(), double(i + 1) / 10.0);
    EXPECT_TRUE(run_folder_complete(r.spec.folder));
    EXPECT_TRUE(std::filesystem::exists(r.spec.folder / "run.log"));
  }
  const SampleSummary ape = figure_summary(out.runs, "ape_rmse_m");
  EXPECT_EQ(ape.n, 4u);
  EXPECT_NEAR(ape.mean, 0.25, 1e-12);
}

TEST(RunBatch, ResumeSkipsCompleteFoldersAndRedoesIncompleteOnes) {
  Fixture f("batch_resume");
  const auto specs = f.specs({1, 2, 3, 4});
  run_batch(specs, f.opt);
  ASSERT_EQ(f.calls(), 4);

  const auto again = run_batch(specs, f.opt);
  EXPECT_EQ(f.calls(), 4);  // nothing ran
  EXPECT_EQ(again.skipped, 4u);
  for (const auto& r : again.runs) {
    EXPECT_TRUE(r.skipped);
    EXPECT_EQ(r.status, RunStatus::kOk);
    EXPECT_TRUE(r.metrics.is_object());
  }

  // An interrupted run (marker left) and one whose metrics are missing are redone.
  std::ofstream(specs[1].folder / kIncompleteMarker) << "interrupted\n";
  std::filesystem::remove(specs[2].folder / "metrics.json");
  std::ofstream(specs[3].folder / "metrics.json") << "{\"scenario\": \"de";  // torn file
  const auto resumed = run_batch(specs, f.opt);
  EXPECT_EQ(f.calls(), 7);
  EXPECT_EQ(resumed.skipped, 1u);
  EXPECT_TRUE(resumed.runs[0].skipped);
  EXPECT_FALSE(resumed.runs[1].skipped);
  EXPECT_FALSE(resumed.runs[2].skipped);
  EXPECT_FALSE(resumed.runs[3].skipped);
  for (const auto& r : resumed.runs) EXPECT_EQ(r.status, RunStatus::kOk);
}

TEST(RunBatch, CrashesAndDivergencesAreFailedRuns) {
  Fixture f("batch_fail");
  const auto out = run_batch(f.specs({13, 666, 42, 5}), f.opt);
  EXPECT_EQ(out.runs[0].status, RunStatus::kDiverged);
  EXPECT_EQ(out.runs[1].status, RunStatus::kCrashed);
  EXPECT_NE(out.runs[1].reason.find("signal 11"), std::string::npos) << out.runs[1].reason;
  EXPECT_NE(out.runs[1].reason.find("run.log"), std::string::npos) << out.runs[1].reason;
  EXPECT_EQ(out.runs[2].status, RunStatus::kCrashed);
  EXPECT_NE(out.runs[2].reason.find("exit status 1"), std::string::npos) << out.runs[2].reason;
  EXPECT_NE(out.runs[2].reason.find("the world fell over"), std::string::npos)
      << out.runs[2].reason;
  EXPECT_EQ(out.runs[3].status, RunStatus::kOk);

  const auto j = group_json(out.runs);
  EXPECT_EQ(j["runs"], 4);
  EXPECT_EQ(j["ok"], 1);
  EXPECT_EQ(j["diverged"], 1);
  EXPECT_EQ(j["crashed"], 2);
  EXPECT_DOUBLE_EQ(j["failure_rate"].get<double>(), 0.75);
  EXPECT_EQ(j["figures"]["ape_rmse_m"]["n"], 1);  // over the run that did not fail
  EXPECT_DOUBLE_EQ(j["figures"]["ape_rmse_m"]["mean"].get<double>(), 0.5);
  EXPECT_EQ(j["figures_completed"]["ape_rmse_m"]["n"], 2);  // the diverged run too
  EXPECT_DOUBLE_EQ(j["figures_completed"]["ape_rmse_m"]["mean"].get<double>(), (1.3 + 0.5) / 2);
  EXPECT_EQ(j["per_run"][1]["status"], "crashed");
  EXPECT_TRUE(j["per_run"][1]["ape_rmse_m"].is_null());
  const auto values = figure_values(out.runs, "ape_rmse_m");
  EXPECT_TRUE(std::isnan(values[0]));  // diverged: left out of the box plot
  EXPECT_DOUBLE_EQ(values[3], 0.5);

  // The crashed run's folder is incomplete: a resume redoes it (and only the failed ones).
  EXPECT_FALSE(run_folder_complete(out.runs[1].spec.folder));
  const int before = f.calls();
  run_batch(f.specs({13, 666, 42, 5}), f.opt);
  EXPECT_EQ(f.calls(), before + 2);
}

TEST(RunBatch, RefusesAFolderHoldingAnotherRun) {
  Fixture f("batch_mismatch");
  run_batch(f.specs({1, 2}, "lio"), f.opt);
  EXPECT_THROW(run_batch(f.specs({1, 2}, "afrlio"), f.opt), std::invalid_argument);
  BatchOptions shorter = f.opt;
  shorter.duration_s = 5.0;
  try {
    run_batch(f.specs({1, 2}, "lio"), shorter);
    FAIL() << "a run of another duration was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("duration"), std::string::npos) << e.what();
  }
  EXPECT_EQ(f.calls(), 2);
  // A policy named in metrics.json must match too.
  auto other_gps = f.specs({1, 2}, "lio");
  for (auto& spec : other_gps) spec.gps = "off";
  EXPECT_THROW(run_batch(other_gps, f.opt), std::invalid_argument);
}

TEST(RunBatch, AcceptsMetricsWhoseGpsKeyHoldsTheFigures) {
  // `afrlio run` writes "gps": {"fixes": ...}; the policy is then not checked.
  Fixture f("batch_gps_object");
  const auto specs = f.specs({3});
  std::filesystem::create_directories(specs[0].folder);
  std::ofstream(specs[0].folder / "metrics.json")
      << R"({"scenario": "demo", "method": "afrlio", "seed": 3, "duration_s": 60,
             "gps": {"fixes": 10}, "ape_rmse_m": 0.3, "failed": false})";
  const auto out = run_batch(specs, f.opt);
  EXPECT_TRUE(out.runs[0].skipped);
  EXPECT_EQ(f.calls(), 0);
}

TEST(RunBatch, CommandLineOfARun) {
  BatchOptions opt;
  opt.program = "/usr/bin/afrlio";
  opt.scenario = "s.yaml";
  opt.duration_arg = 2.5;
  opt.render = false;
  const auto argv = run_command_line({"lrio", "off", 9, "out/9"}, opt);
  const std::vector<std::string> expected = {"/usr/bin/afrlio", "run", "s.yaml", "--method",
                                             "lrio", "--gps", "off", "--seed", "9", "--out",
                                             "out/9", "--duration", "2.5", "--no-render"};
  EXPECT_EQ(argv, expected);
}

TEST(BatchSetup, RejectsBadCountsAndFolders) {
  EXPECT_THROW(require_positive("jobs", 0), std::invalid_argument);
  EXPECT_NO_THROW(require_positive("jobs", 1));
  EXPECT_EQ(seed_range(7, 3), (std::vector<std::uint64_t>{7, 8, 9}));
  EXPECT_THROW(seed_range(7, 0), std::invalid_argument);
  EXPECT_THROW(seed_range(std::uint64_t(std::numeric_limits<long long>::max()), 2),
               std::invalid_argument);
  EXPECT_THROW(require_writable_folder("/proc/afrlio-not-here"), std::invalid_argument);
  TempDir dir("setup");
  EXPECT_NO_THROW(require_writable_folder(dir.path() / "a" / "b"));
  EXPECT_TRUE(std::filesystem::is_directory(dir.path() / "a" / "b"));
}

TEST(BatchSetup, ChecksTheScenarioBeforeAnything) {
  const CheckedScenario c = check_scenario(kDemo, 5.0);
  EXPECT_EQ(c.name, "demo");
  EXPECT_DOUBLE_EQ(c.duration_s, 5.0);
  EXPECT_DOUBLE_EQ(check_scenario(kDemo, 1e6).duration_s, 60.0);
  TempDir dir("bad_scenario");
  std::ofstream(dir.path() / "bad.yaml") << "name: bad\nduration: -3\n";
  EXPECT_THROW(check_scenario(dir.path() / "bad.yaml", -1), ScenarioError);
}

TEST(MonteCarlo, WritesTheSummary) {
  TempDir dir("mc_summary");
  MonteCarloOptions opt = fake_montecarlo(dir, 5);
  opt.seed_base = 11;  // 11..15: 13 diverges
  const auto out = run_montecarlo(opt);
  ASSERT_FALSE(out.batch.interrupted);
  std::ifstream in(opt.out / "summary.json");
  const auto s = nlohmann::json::parse(in);
  EXPECT_EQ(s["scenario"], "demo");
  EXPECT_EQ(s["method"], "afrlio");
  EXPECT_EQ(s["seed_base"], 11);
  EXPECT_EQ(s["runs"], 5);
  EXPECT_DOUBLE_EQ(s["failure_rate"].get<double>(), 0.2);
  const auto& ape = s["figures"]["ape_rmse_m"];
  EXPECT_EQ(ape["n"], 4);
  EXPECT_NEAR(ape["mean"].get<double>(), (1.1 + 1.2 + 1.4 + 1.5) / 4.0, 1e-12);
  EXPECT_NEAR(ape["median"].get<double>(), 1.3, 1e-12);
  for (const char* k : {"std", "p95", "ci95"}) EXPECT_FALSE(ape[k].is_null()) << k;
  EXPECT_LT(ape["ci95"][0].get<double>(), ape["mean"].get<double>());
  EXPECT_GT(ape["ci95"][1].get<double>(), ape["mean"].get<double>());
  EXPECT_TRUE(s["figures"].contains("rpe_rmse_m"));
  EXPECT_FALSE(s["figures"].contains("final_error_m"));  // null in every run
  for (auto seed : {11, 12, 13, 14, 15})
    EXPECT_TRUE(run_folder_complete(opt.out / std::to_string(seed)));
  EXPECT_NE(montecarlo_markdown(s).find("| ape_rmse_m | 4 | 1.30 |"), std::string::npos)
      << montecarlo_markdown(s);
  EXPECT_NE(montecarlo_markdown(s).find("- seed 13: diverged"), std::string::npos)
      << montecarlo_markdown(s);

  opt.jobs = 0;
  EXPECT_THROW(run_montecarlo(opt), std::invalid_argument);
}

}  // namespace
}  // namespace afrlio::tools
