#include "tools/run/progress.hpp"

#include <cmath>

namespace afrlio::tools {

using Clock = std::chrono::steady_clock;

BatchProgress::BatchProgress(std::string label, std::size_t total, std::size_t skipped, bool tty,
                             std::FILE* out)
    : label_(std::move(label)), total_(total), skipped_(skipped), tty_(tty), out_(out),
      t0_(Clock::now()), last_draw_(t0_) {}

double BatchProgress::eta_s() const {
  const std::size_t remaining = total_ - skipped_ - done_;
  if (remaining == 0) return 0.0;
  if (done_ == 0) return -1.0;
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0_).count();
  return elapsed / double(done_) * double(remaining);
}

std::string BatchProgress::format_duration(double s) {
  if (s < 0 || !std::isfinite(s)) return "--";
  const long total = std::lround(s);
  char buf[32];
  if (total >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", total / 3600, (total % 3600) / 60);
  else if (total >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", total / 60, total % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", total);
  return buf;
}

void BatchProgress::finished(bool failed, const std::string& what) {
  ++done_;
  if (failed) ++failed_;
  if (tty_) {
    draw(0);
    return;
  }
  std::fprintf(out_, "%s: %zu / %zu runs%s, %zu failed, %s left: %s%s\n", label_.c_str(),
               skipped_ + done_, total_, skipped_ ? (" (" + std::to_string(skipped_) +
                                                     " already complete)").c_str()
                                                  : "",
               failed_, format_duration(eta_s()).c_str(), what.c_str(), failed ? " FAILED" : "");
  std::fflush(out_);
}

void BatchProgress::tick(std::size_t running) {
  if (!tty_) return;
  const auto now = Clock::now();
  if (drawn_ && now - last_draw_ < std::chrono::milliseconds(200)) return;
  draw(running);
}

void BatchProgress::draw(std::size_t running) {
  constexpr int kWidth = 30;
  const std::size_t finished = skipped_ + done_;
  const int filled = total_ ? int(double(kWidth) * double(finished) / double(total_)) : kWidth;
  std::string bar(std::size_t(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(out_, "\r%s [%s] %zu/%zu runs, %zu running, %zu failed, %s left   ",
               label_.c_str(), bar.c_str(), finished, total_, running, failed_,
               format_duration(eta_s()).c_str());
  std::fflush(out_);
  drawn_ = true;
  last_draw_ = Clock::now();
}

void BatchProgress::close() {
  if (tty_ && drawn_) {
    draw(0);
    std::fputc('\n', out_);
    std::fflush(out_);
  }
}

}  // namespace afrlio::tools
