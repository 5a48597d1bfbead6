#pragma once
// Progress of a batch of runs on stderr (../shared/spec/cli.md): a bar redrawn in place on a
// terminal, one plain line per finished run otherwise, with an estimate of the time left from the
// runs finished so far in this invocation (skipped runs of a resume are not counted in the rate).
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>

namespace afrlio::tools {

class BatchProgress {
 public:
  // `total` runs of which `skipped` were already complete; `tty`: redraw a bar in place.
  BatchProgress(std::string label, std::size_t total, std::size_t skipped, bool tty,
                std::FILE* out = stderr);

  // One run finished (ok or failed), `what` names it for the plain-line mode.
  void finished(bool failed, const std::string& what);
  // Redraws the bar (at most every 0.2 s) with the number of runs in progress.
  void tick(std::size_t running);
  // Ends the bar's line.
  void close();

  // Seconds left by the mean rate so far; negative while no run has finished.
  double eta_s() const;
  static std::string format_duration(double seconds);

 private:
  void draw(std::size_t running);
  std::string label_;
  std::size_t total_, skipped_, done_ = 0, failed_ = 0;
  bool tty_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point t0_, last_draw_;
  bool drawn_ = false;
};

}  // namespace afrlio::tools
