// `afrlio render RUNDIR` end to end: exit 0 and three images; exit 2 and a sentence naming the
// file for a bad folder.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "tests/render/run_folder.hpp"
#include "tests/shell_command.hpp"

namespace afrlio::tests {
namespace {

struct Result {
  int status = -1;
  std::string err;
};

Result run_afrlio(const std::string& args, const std::filesystem::path& dir) {
  const std::filesystem::path err_file = dir / "stderr.txt";
  Result r;
  r.status = test_support::shell_status(std::string(AFRLIO_BINARY) + " " + args + " > /dev/null 2> " +
                                        err_file.string());
  r.err = test_support::read_file(err_file);
  return r;
}

TEST(RenderCli, DrawsTheThreeImages) {
  TempDir folder("cli");
  const auto run = folder.path() / "run";
  std::filesystem::create_directories(run);
  SyntheticRun cfg;
  cfg.frames = 300;
  write_run_folder(run, cfg);
  const Result r = run_afrlio("render " + run.string(), folder.path());
  EXPECT_EQ(r.status, 0) << r.err;
  for (const char* f : {"trajectory.png", "scene.png", "timeline.png"})
    EXPECT_TRUE(std::filesystem::is_regular_file(run / f)) << f;
}

TEST(RenderCli, BadInputExitsTwoNamingTheFile) {
  TempDir folder("cli-bad");
  Result r = run_afrlio("render " + (folder.path() / "absent").string(), folder.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("absent"), std::string::npos) << r.err;

  const auto run = folder.path() / "run";
  std::filesystem::create_directories(run);
  SyntheticRun cfg;
  cfg.frames = 50;
  write_run_folder(run, cfg);
  std::filesystem::remove(run / "metrics.json");
  r = run_afrlio("render " + run.string(), folder.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("metrics.json is missing"), std::string::npos) << r.err;

  // A malformed file: the sentence names the file, its line and the column.
  write_run_folder(run, cfg);
  std::string timeline = test_support::read_file(run / "timeline.csv");
  const std::size_t third_line = timeline.find('\n', timeline.find('\n') + 1) + 1;
  timeline.replace(timeline.find(",lidar,", third_line), 7, ",sonar,");
  write_file(run / "timeline.csv", timeline);
  r = run_afrlio("render " + run.string(), folder.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("timeline.csv:3: column \"mode\" has \"sonar\""), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(run / "trajectory.png"));

  r = run_afrlio("render", folder.path());  // usage
  EXPECT_EQ(r.status, 2);
}

}  // namespace
}  // namespace afrlio::tests
