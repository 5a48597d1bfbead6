// `afrlio bench rays`: the JSON contract, agreement with the baseline and bad input (exit 2).
// No speed is asserted here (speed belongs to the CLI's own figures and the benchmarks).
#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

struct CliRun {
  int exit_code = -1;
  std::string out;
};

CliRun run(const std::string& args) {
  const std::string cmd = std::string(AFRLIO_BINARY) + " " + args + " 2>&1";
  CliRun r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), pipe)) r.out += buf.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

const std::string kScenarios = std::string(AFRLIO_SOURCE_DIR) + "/scenarios/";

TEST(BenchCli, JsonReportsTheEngineAndTheBaseline) {
  const CliRun r = run("bench rays " + kScenarios +
                       "bench_tunnel.yaml --json --quiet --scans 2 "
                       "--repeats 1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("rays").get<int>(), 2 * 16 * 1800);
  for (const char* key : {"mrays_per_s", "baseline_mrays_per_s", "speedup"})
    EXPECT_GT(j.at(key).get<double>(), 0.0) << key;
  EXPECT_GE(j.at("threads").get<int>(), 1);
  // The two casters agree (hit/miss, range within 5 cm) on nearly every ray.
  EXPECT_LT(j.at("mismatched_hits").get<int>(), 2 * 16 * 1800 / 200);
  EXPECT_GT(j.at("hit_fraction").get<double>(), 0.5);  // inside and around a tunnel
}

TEST(BenchCli, BadWorldExitsTwoNamingTheObject) {
  const auto path = std::filesystem::temp_directory_path() / "afrlio_bench_bad.yaml";
  {
    std::ofstream out(path);
    out << "name: bad\nduration: 10\nworld:\n  tunnels:\n"
           "    - {from: [0, 0], to: [50, 0]}\n    - {from: [20, -20], to: [20, 20]}\n"
           "trajectory:\n  waypoints: [[0, 0], [10, 0]]\n";
  }
  const CliRun r = run("bench rays " + path.string() + " --json --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("world.tunnels[1] overlaps world.tunnels[0]"), std::string::npos) << r.out;
  std::filesystem::remove(path);
  EXPECT_EQ(run("bench rays /nonexistent.yaml").exit_code, 2);
}

}  // namespace
