#pragma once
// What `afrlio compare` and `afrlio montecarlo` share on the command line: the flags of a batch
// (--jobs, --seed-base, --out, --duration, --no-render, --quiet), the request they fill, the
// signals that interrupt it and the exit status of its errors (../shared/spec/cli.md).
#include <filesystem>
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "tools/cli/commands.hpp"
#include "tools/run/batch_setup.hpp"
#include "tools/run/run_batch.hpp"

namespace afrlio::tools {

struct BatchFlags {
  std::string scenario, out;
  long long runs = 0, seed_base = -1;
  int jobs = 1;  // add_batch_flags sets the default: the number of cores
  double duration = -1.0;
  bool no_render = false, quiet = false;
};

// Adds --jobs, --seed-base, --out, --duration, --no-render and --quiet to `cmd`, bound to
// `flags`; out_help and no_render_help say what the command's own default folder and images are.
void add_batch_flags(CLI::App& cmd, BatchFlags& flags, const std::string& out_help,
                     const std::string& no_render_help);

// Copies the flags into `request`, with the program to spawn, whether stderr is a terminal and a
// stop flag set by SIGINT / SIGTERM (handlers installed here).
void fill_batch_request(const BatchFlags& flags, BatchRequest& request);

// True when the batch was interrupted, after one line on stderr: the unfinished runs in `out` are
// marked INCOMPLETE and the same command resumes them. The command then exits kExitFailure.
bool report_interrupted(const std::string& command, const BatchOutcome& batch,
                        const std::filesystem::path& out);

// kExitFailure, with the first run's reason on stderr, when every run of the batch crashed;
// kExitOk otherwise.
int crash_status(const std::string& command, const BatchOutcome& batch);

// Runs `body` (which returns the exit status) and turns what it throws into the command's exit
// status, with one line on stderr: a ScenarioError or std::invalid_argument is bad input (2),
// anything else a failure (1).
int run_batch_command(const std::string& command, const std::function<int()>& body);

// Makes `cmd` run `body` through run_batch_command and put its exit status in `result`.
void set_batch_callback(CLI::App& cmd, CommandResult& result, const std::string& command,
                        std::function<int()> body);

}  // namespace afrlio::tools
