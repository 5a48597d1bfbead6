#include "switching.hpp"

namespace afrlio::odometry_test {

std::vector<DegradedSpan> degraded_spans(const std::vector<Frame>& frames, int min_frames, int merge_frames) {
  std::vector<DegradedSpan> spans;
  std::size_t i = 0;
  while (i < frames.size()) {
    if (!frames[i].truth_degraded) {
      ++i;
      continue;
    }
    const std::size_t start = i;
    std::size_t last_degraded = i;
    int degraded = 0;
    while (i < frames.size()) {
      if (frames[i].truth_degraded) {
        last_degraded = i;
        ++degraded;
      } else if (static_cast<int>(i - last_degraded) >= merge_frames) {
        break;
      }
      ++i;
    }
    if (degraded >= min_frames) {
      const std::size_t end = last_degraded + 1;
      spans.push_back({frames[start].t, end < frames.size() ? frames[end].t : frames.back().t + 0.1});
    }
    i = last_degraded + 1;
  }
  return spans;
}

std::optional<double> first_in_mode(const std::vector<Frame>& frames, double t0, fusion::Mode mode) {
  for (const Frame& f : frames) {
    if (f.t >= t0 - 1e-9 && f.mode == mode) return f.t;
  }
  return std::nullopt;
}

int radar_entries(const std::vector<Frame>& frames) {
  int n = 0;
  for (std::size_t i = 1; i < frames.size(); ++i) {
    n += frames[i - 1].mode == fusion::Mode::kLidar && frames[i].mode == fusion::Mode::kRadar;
  }
  return n;
}

}  // namespace afrlio::odometry_test
