// `afrlio montecarlo` and `afrlio compare` end to end with the real binary on demo.yaml, cut to a
// few simulated seconds: the output files and keys, resume, and the bad-input exits.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "tests/shell_command.hpp"
#include "tests/temp_dir.hpp"
#include "tools/run/run_folder.hpp"

namespace afrlio::tools {
namespace {

using test_support::read_file;
using test_support::TempDir;

const std::string kDemo = std::string(AFRLIO_SOURCE_DIR) + "/scenarios/demo.yaml";
constexpr const char* kShort = " --duration 3 ";

struct Result {
  int status = -1;
  std::string out, err;
};

Result afrlio(const std::string& args, const TempDir& dir) {
  const auto out = dir.path() / "stdout.txt", err = dir.path() / "stderr.txt";
  const int status = test_support::shell_status(std::string(AFRLIO_BINARY) + " " + args + " > " + out.string() +
                                                " 2> " + err.string());
  return {status, read_file(out), read_file(err)};
}

nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

TEST(MonteCarloCli, RunsSummarisesAndResumes) {
  TempDir dir("cli_mc");
  const auto out = dir.path() / "mc";
  const std::string args = "montecarlo " + kDemo + " --runs 2 --jobs 2 --seed-base 5" + kShort +
                           "--no-render --out " + out.string();
  const Result r = afrlio(args, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("# afrlio montecarlo: demo, afrlio / adaptive"), std::string::npos) << r.out;
  for (const char* seed : {"5", "6"}) {
    EXPECT_TRUE(run_folder_complete(out / seed)) << seed;
    const auto m = read_json(out / seed / "metrics.json");
    EXPECT_EQ(m["seed"], std::stoi(seed));
    EXPECT_DOUBLE_EQ(m["duration_s"].get<double>(), 3.0);
  }
  const auto s = read_json(out / "summary.json");
  EXPECT_EQ(s["runs"], 2);
  EXPECT_EQ(s["seed_base"], 5);
  EXPECT_EQ(s["crashed"], 0);
  EXPECT_EQ(s["ok"].get<int>() + s["diverged"].get<int>(), 2);
  EXPECT_DOUBLE_EQ(s["failure_rate"].get<double>(), s["diverged"].get<double>() / 2.0);
  // Whatever the estimator did in 3 s, both runs wrote their figures.
  const auto& distance = s["figures_completed"]["distance_m"];
  EXPECT_EQ(distance["n"], 2);
  for (const char* k : {"mean", "std", "median", "p95", "ci95"})
    EXPECT_TRUE(distance[k].is_number() || distance[k].is_array()) << k << ": " << distance.dump();
  if (s["ok"].get<int>() > 0) {
    EXPECT_EQ(s["figures"]["duration_s"]["n"].get<int>(), s["ok"].get<int>());
  }
  EXPECT_EQ(s["timing"]["runs_started"], 2);

  // A rerun skips both complete runs and leaves their files alone.
  const auto stamp = std::filesystem::last_write_time(out / "5" / "metrics.json");
  const Result again = afrlio(args, dir);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("0 runs (2 already complete)"), std::string::npos) << again.err;
  EXPECT_EQ(std::filesystem::last_write_time(out / "5" / "metrics.json"), stamp);
  // An interrupted run is redone.
  std::ofstream(out / "6" / kIncompleteMarker) << "interrupted\n";
  const Result resumed = afrlio(args, dir);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("1 runs (1 already complete)"), std::string::npos) << resumed.err;
  EXPECT_TRUE(run_folder_complete(out / "6"));
}

TEST(MonteCarloCli, BadInputExitsTwoBeforeAnyRun) {
  TempDir dir("cli_bad");
  const auto out = dir.path() / "never";
  auto expect_bad = [&](const std::string& args, const std::string& needle) {
    const Result r = afrlio(args, dir);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\n" << r.err;
  };
  const std::string base = "montecarlo " + kDemo + " --out " + out.string();
  expect_bad(base + " --runs 2 --jobs 0", "--jobs must be at least 1, not 0");
  expect_bad(base + " --runs 0", "--runs must be at least 1, not 0");
  expect_bad(base, "--runs");  // required
  expect_bad(base + " --runs 2 --method slam", "--method");
  expect_bad("compare " + kDemo + " --out " + out.string() + " --jobs 0", "--jobs");
  expect_bad("compare " + kDemo + " --out " + out.string() + " --runs 0", "--runs");
  EXPECT_FALSE(std::filesystem::exists(out));

  expect_bad("montecarlo " + kDemo + " --runs 1 --out /proc/afrlio-mc", "/proc/afrlio-mc");
  expect_bad("compare " + kDemo + " --runs 1 --out /proc/afrlio-cmp", "/proc/afrlio-cmp");

  std::ofstream(dir.path() / "bad.yaml") << "name: bad\nduration: 10\nworld: {}\ntrajectory:\n"
                                            "  waypoints: [[0, 0]]\n  speed: 1\n";
  expect_bad("montecarlo " + (dir.path() / "bad.yaml").string() + " --runs 1 --out " +
                 out.string(),
             "bad.yaml");
  expect_bad("compare " + (dir.path() / "bad.yaml").string() + " --out " + out.string(),
             "bad.yaml");
  EXPECT_FALSE(std::filesystem::exists(out));  // no run folder, no simulation
  expect_bad("montecarlo " + (dir.path() / "missing.yaml").string() + " --runs 1 --out " +
                 out.string(),
             "missing.yaml");
}

TEST(CompareCli, WritesTheTablesOfEveryConfiguration) {
  TempDir dir("cli_compare");
  const auto out = dir.path() / "cmp";
  const Result r = afrlio("compare " + kDemo + " --runs 1 --jobs 2" + std::string(kShort) +
                              "--no-render --quiet --out " + out.string(),
                          dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // --quiet
  EXPECT_NE(r.out.find("| | LIO | RIO | LRIO | AF-RLIO |"), std::string::npos) << r.out;
  EXPECT_EQ(read_file(out / "compare.md"), r.out);
  const auto j = read_json(out / "compare.json");
  ASSERT_EQ(j["configurations"].size(), 7u);
  for (const auto& c : j["configurations"]) {
    const std::string name = c["method"].get<std::string>() + "-" + c["gps"].get<std::string>();
    EXPECT_EQ(c["runs"], 1) << name;
    EXPECT_EQ(c["crashed"], 0) << name << ": " << c["per_run"].dump();
    EXPECT_TRUE(run_folder_complete(out / name / "1")) << name;
  }
}

}  // namespace
}  // namespace afrlio::tools
