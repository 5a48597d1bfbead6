// The process pool (tools/run/process_pool.hpp) with /bin/sh children: exit codes, crashes,
// logs, the bound on parallel jobs, and a stop.
#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tests/temp_dir.hpp"
#include "tools/run/process_pool.hpp"

namespace afrlio::tools {
namespace {

using test_support::TempDir;

ProcessJob shell(const std::string& script, const std::filesystem::path& log = {}) {
  return {{"/bin/sh", "-c", script}, log, {}};
}

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ProcessPool, AJobsEnvironmentIsSetOverTheParents) {
  TempDir dir("pool_env");
  ::setenv("AFRLIO_POOL_TEST_A", "parent", 1);
  ::setenv("AFRLIO_POOL_TEST_B", "kept", 1);
  ProcessJob job = shell("echo \"$AFRLIO_POOL_TEST_A $AFRLIO_POOL_TEST_B $AFRLIO_POOL_TEST_C\"",
                         dir.path() / "log");
  job.env = {"AFRLIO_POOL_TEST_A=child", "AFRLIO_POOL_TEST_C=new"};
  PoolOptions opt;
  const auto r = run_process_pool({job, shell("echo \"$AFRLIO_POOL_TEST_A\"", dir.path() / "log2")},
                                  opt);
  ASSERT_TRUE(r[0].ok() && r[1].ok());
  EXPECT_EQ(slurp(dir.path() / "log"), "child kept new\n");
  EXPECT_EQ(slurp(dir.path() / "log2"), "parent\n");  // a job without env: the parent's
  ::unsetenv("AFRLIO_POOL_TEST_A");
  ::unsetenv("AFRLIO_POOL_TEST_B");
}

TEST(ProcessPool, ReportsExitCodesAndCrashesWithoutStopping) {
  PoolOptions opt;
  opt.jobs = 2;
  std::size_t done = 0;
  opt.on_done = [&](const ProcessResult&) { ++done; };
  const auto r = run_process_pool({shell("exit 0"), shell("exit 3"), shell("kill -SEGV $$"),
                                   {{"/nonexistent/afrlio"}, {}, {}}, shell("exit 0")},
                                  opt);
  ASSERT_EQ(r.size(), 5u);
  EXPECT_EQ(done, 5u);
  EXPECT_TRUE(r[0].ok());
  EXPECT_FALSE(r[1].ok());
  EXPECT_EQ(r[1].exit_code, 3);
  EXPECT_EQ(r[1].error, "exit status 3");
  EXPECT_FALSE(r[2].ok());
  EXPECT_EQ(r[2].signal, SIGSEGV);
  EXPECT_NE(r[2].error.find("signal 11"), std::string::npos) << r[2].error;
  EXPECT_FALSE(r[3].started);
  EXPECT_NE(r[3].error.find("/nonexistent/afrlio"), std::string::npos) << r[3].error;
  EXPECT_TRUE(r[4].ok());  // the pool went on after the crash and the failed start
  for (std::size_t i = 0; i < r.size(); ++i) EXPECT_EQ(r[i].index, i);
}

TEST(ProcessPool, WritesStdoutAndStderrToTheLog) {
  TempDir dir("pool_log");
  PoolOptions opt;
  const auto log = dir.path() / "job.log";
  const auto r = run_process_pool({shell("echo to-stdout; echo to-stderr >&2", log)}, opt);
  ASSERT_TRUE(r[0].ok());
  const std::string text = slurp(log);
  EXPECT_NE(text.find("to-stdout"), std::string::npos);
  EXPECT_NE(text.find("to-stderr"), std::string::npos);
}

// Each job appends "+" when it starts and "-" when it ends: the depth never exceeds `jobs`.
TEST(ProcessPool, RunsAtMostJobsAtOnce) {
  TempDir dir("pool_bound");
  const auto trace = dir.path() / "trace";
  std::vector<ProcessJob> jobs;
  for (int i = 0; i < 6; ++i)
    jobs.push_back(shell("echo + >> " + trace.string() + "; sleep 0.2; echo - >> " +
                         trace.string()));
  PoolOptions opt;
  opt.jobs = 2;
  const auto r = run_process_pool(jobs, opt);
  for (const auto& x : r) EXPECT_TRUE(x.ok());
  std::ifstream in(trace);
  std::string line;
  int depth = 0, max_depth = 0, starts = 0;
  while (std::getline(in, line)) {
    if (line == "+") ++depth, ++starts;
    if (line == "-") --depth;
    max_depth = std::max(max_depth, depth);
  }
  EXPECT_EQ(starts, 6);
  EXPECT_EQ(depth, 0);
  EXPECT_LE(max_depth, 2);
  EXPECT_GE(max_depth, 2);  // two sleeps of 0.2 s started together do overlap
}

TEST(ProcessPool, StopInterruptsRunningJobsAndStartsNoMore) {
  std::atomic<bool> stop{false};
  PoolOptions opt;
  opt.jobs = 1;
  opt.stop = &stop;
  int ticks = 0;
  opt.on_tick = [&](std::size_t running) {
    if (running > 0 && ++ticks == 3) stop.store(true);
  };
  const auto r = run_process_pool({shell("exec sleep 20"), shell("exit 0"), shell("exit 0")}, opt);
  EXPECT_TRUE(r[0].interrupted);
  EXPECT_EQ(r[0].signal, SIGINT);  // sh dies of the SIGINT it was sent
  EXPECT_LT(r[0].wall_s, 10.0);
  EXPECT_TRUE(r[1].interrupted);
  EXPECT_FALSE(r[1].started);
  EXPECT_TRUE(r[2].interrupted);
}

TEST(ProcessPool, RejectsBadOptions) {
  PoolOptions opt;
  opt.jobs = 0;
  EXPECT_THROW(run_process_pool({shell("exit 0")}, opt), std::invalid_argument);
  opt.jobs = 1;
  EXPECT_THROW(run_process_pool({ProcessJob{}}, opt), std::invalid_argument);
  EXPECT_TRUE(run_process_pool({}, opt).empty());
}

TEST(ProcessPool, FindsItsOwnExecutable) {
  const auto self = self_executable();
  EXPECT_TRUE(std::filesystem::is_regular_file(self)) << self;
  EXPECT_NE(self.filename().string().find("test_run_tools"), std::string::npos) << self;
}

}  // namespace
}  // namespace afrlio::tools
