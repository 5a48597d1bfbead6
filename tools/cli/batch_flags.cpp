#include "tools/cli/batch_flags.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <iostream>
#include <stdexcept>
#include <thread>
#include <utility>

#include "tools/cli/commands.hpp"
#include "tools/run/batch_summary.hpp"
#include "tools/run/process_pool.hpp"
#include "tools/scenario/loader.hpp"

namespace afrlio::tools {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_batch_signal(int) { g_stop.store(true); }

}  // namespace

void add_batch_flags(CLI::App& cmd, BatchFlags& f, const std::string& out_help,
                     const std::string& no_render_help) {
  f.jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  cmd.add_option("--jobs", f.jobs, "Runs at once (default: the number of cores)");
  cmd.add_option("--seed-base", f.seed_base, "First seed (default: the scenario's seed)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--out", f.out, out_help);
  cmd.add_option("--duration", f.duration, "Only the first S seconds of each run")
      ->check(CLI::PositiveNumber);
  cmd.add_flag("--no-render", f.no_render, no_render_help);
  cmd.add_flag("--quiet", f.quiet, "No progress on stderr");
}

void fill_batch_request(const BatchFlags& f, BatchRequest& r) {
  r.scenario = f.scenario;
  r.runs = f.runs;
  r.jobs = f.jobs;
  r.seed_base = f.seed_base;
  r.out = f.out;
  r.duration = f.duration;
  r.render = !f.no_render;
  r.quiet = f.quiet;
  r.tty = isatty(STDERR_FILENO) != 0;
  r.stop = &g_stop;
  std::signal(SIGINT, on_batch_signal);
  std::signal(SIGTERM, on_batch_signal);
  r.program = self_executable();
}

bool report_interrupted(const std::string& command, const BatchOutcome& batch,
                        const std::filesystem::path& out) {
  if (!batch.interrupted) return false;
  std::cerr << "afrlio " << command << ": interrupted; the unfinished runs in " << out.string()
            << " are marked INCOMPLETE: rerun the same command to resume\n";
  return true;
}

int crash_status(const std::string& command, const BatchOutcome& batch) {
  const GroupCounts c = count_runs(batch.runs);
  if (c.crashed != c.runs) return kExitOk;
  std::cerr << "afrlio " << command << ": every run crashed (first: " << batch.runs.front().reason
            << ")\n";
  return kExitFailure;
}

int run_batch_command(const std::string& command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "afrlio " << command << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "afrlio " << command << ": " << e.what() << "\n";
    return kExitFailure;
  }
}

void set_batch_callback(CLI::App& cmd, CommandResult& result, const std::string& command,
                        std::function<int()> body) {
  cmd.callback([&result, command, body = std::move(body)] {
    result.exit_code = run_batch_command(command, body);
  });
}

}  // namespace afrlio::tools
