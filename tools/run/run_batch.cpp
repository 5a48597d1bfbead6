#include "tools/run/run_batch.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "tools/run/process_pool.hpp"
#include "tools/run/progress.hpp"
#include "tools/run/run_folder.hpp"
#include "tools/scenario/simulation.hpp"

namespace afrlio::tools {
namespace {

constexpr const char* kRunLog = "run.log";

nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot be read");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(file.string() + ": not valid JSON: " + e.what());
  }
}

// Empty when the complete folder holds the run `spec` describes, else what differs.
std::string mismatch(const nlohmann::json& m, const RunSpec& spec, const BatchOptions& opt) {
  auto str = [&](const char* key) {
    return m.contains(key) && m[key].is_string() ? m[key].get<std::string>() : std::string("?");
  };
  if (str("scenario") != opt.scenario_name) return "scenario " + str("scenario");
  if (str("method") != spec.method) return "method " + str("method");
  // outputs.md uses "gps" both for the policy name and for the GPS figures object: check the
  // policy when metrics.json names it ("gps" as a string, or "gps_policy").
  const std::string policy = m.contains("gps_policy") ? str("gps_policy") : str("gps");
  if (policy != "?" && policy != spec.gps) return "GPS policy " + policy;
  if (!m.contains("seed") || !m["seed"].is_number() || m["seed"].get<std::uint64_t>() != spec.seed)
    return "seed " + (m.contains("seed") ? m["seed"].dump() : std::string("?"));
  const double d = m.contains("duration_s") && m["duration_s"].is_number()
                       ? m["duration_s"].get<double>()
                       : -1.0;
  if (std::abs(d - opt.duration_s) > 1e-6 * std::max(1.0, opt.duration_s))
    return "duration " + m.value("duration_s", nlohmann::json()).dump() + " s";
  return {};
}

std::string log_tail(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

// Fills status / reason / metrics from the folder after the child exited `ok`.
void read_outcome(RunResult& r, bool exited_ok, const std::string& exit_error) {
  const auto& dir = r.spec.folder;
  r.reason.clear();  // the placeholder set before the run ("not run: ...")
  if (!exited_ok) {
    r.status = RunStatus::kCrashed;
    const std::string tail = log_tail(dir / kRunLog);
    r.reason = exit_error + " (" + (dir / kRunLog).string() + (tail.empty() ? "" : ": " + tail) + ")";
    return;
  }
  if (!run_folder_complete(dir)) {
    r.status = RunStatus::kCrashed;
    r.reason = "exited 0 but left " + dir.string() + " incomplete";
    return;
  }
  try {
    r.metrics = read_json(dir / "metrics.json");
  } catch (const std::exception& e) {
    r.status = RunStatus::kCrashed;
    r.reason = e.what();
    return;
  }
  const bool diverged = r.metrics.value("failed", false);
  r.status = diverged ? RunStatus::kDiverged : RunStatus::kOk;
  if (diverged) r.reason = "the estimator diverged (metrics.json: failed)";
}

std::string spec_name(const RunSpec& s) {
  return s.method + "/" + s.gps + " seed " + std::to_string(s.seed);
}

}  // namespace

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::kOk: return "ok";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kCrashed: return "crashed";
    case RunStatus::kInterrupted: return "interrupted";
  }
  return "crashed";
}

void require_writable_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw std::invalid_argument("--out " + dir.string() + ": cannot create the folder" +
                                (ec ? ": " + ec.message() : ""));
  const auto probe = dir / ".afrlio-write-test";
  {
    std::ofstream f(probe);
    f << "probe\n";
    f.flush();
    if (!f) throw std::invalid_argument("--out " + dir.string() + ": cannot write in the folder");
  }
  std::filesystem::remove(probe, ec);
}

int threads_per_run(int jobs) {
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores / std::max(1, jobs));
}

std::vector<std::string> run_command_line(const RunSpec& spec, const BatchOptions& opt) {
  std::vector<std::string> argv = {opt.program.string(), "run", opt.scenario.string(),
                                   "--method", spec.method, "--gps", spec.gps,
                                   "--seed", std::to_string(spec.seed),
                                   "--out", spec.folder.string()};
  if (opt.duration_arg > 0) {
    std::ostringstream d;
    d.precision(17);
    d << opt.duration_arg;
    argv.insert(argv.end(), {"--duration", d.str()});
  }
  if (!opt.render) argv.push_back("--no-render");
  return argv;
}

BatchOutcome run_batch(const std::vector<RunSpec>& specs, const BatchOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  BatchOutcome out;
  out.runs.resize(specs.size());
  std::vector<ProcessJob> jobs;
  std::vector<std::size_t> job_spec;  // job -> spec index
  const int threads = opt.threads_per_run >= 0 ? opt.threads_per_run : threads_per_run(opt.jobs);
  const std::string threads_env = std::string(kThreadsVariable) + "=" + std::to_string(threads);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    RunResult& r = out.runs[i];
    r.spec = specs[i];
    if (run_folder_complete(specs[i].folder)) {
      nlohmann::json m;
      try {
        m = read_json(specs[i].folder / "metrics.json");
      } catch (const std::runtime_error&) {
        continue;  // an unreadable metrics.json: the run is redone
      }
      const std::string diff = mismatch(m, specs[i], opt);
      if (!diff.empty())
        throw std::invalid_argument(specs[i].folder.string() + " holds a complete run of " + diff +
                                    ", not of " + spec_name(specs[i]) + " (" + opt.scenario_name +
                                    ", " + std::to_string(opt.duration_s) +
                                    " s): choose another --out");
      r.skipped = true;
      read_outcome(r, true, "");
      ++out.skipped;
    }
  }
  for (std::size_t i = 0; i < specs.size(); ++i) {
    RunResult& r = out.runs[i];
    if (r.skipped) continue;
    std::error_code ec;
    std::filesystem::create_directories(specs[i].folder, ec);
    if (ec)
      throw std::invalid_argument(specs[i].folder.string() + ": cannot create the run folder: " +
                                  ec.message());
    jobs.push_back({run_command_line(specs[i], opt), specs[i].folder / kRunLog, {threads_env}});
    job_spec.push_back(i);
    r.status = RunStatus::kInterrupted;  // until its child reports
    r.reason = "not run: the batch was interrupted";
  }

  BatchProgress progress(opt.label, specs.size(), out.skipped, opt.tty);
  PoolOptions pool;
  pool.jobs = opt.jobs;
  pool.stop = opt.stop;
  pool.on_done = [&](const ProcessResult& p) {
    RunResult& r = out.runs[job_spec[p.index]];
    r.wall_s = p.wall_s;
    r.cpu_s = p.cpu_s;
    // A child stopped by the interruption leaves its folder INCOMPLETE (redone on resume).
    if (p.interrupted && !(p.ok() && run_folder_complete(r.spec.folder))) {
      r.reason = "interrupted";
      return;
    }
    read_outcome(r, p.ok(), p.error);
    if (!opt.quiet)
      progress.finished(r.failed(), spec_name(r.spec) + " in " +
                                        BatchProgress::format_duration(p.wall_s));
  };
  if (!opt.quiet) pool.on_tick = [&](std::size_t running) { progress.tick(running); };
  run_process_pool(jobs, pool);
  for (const auto& r : out.runs)
    if (r.status == RunStatus::kInterrupted) out.interrupted = true;
  if (!opt.quiet) progress.close();
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace afrlio::tools
