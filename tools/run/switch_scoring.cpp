#include "tools/run/switch_scoring.hpp"

#include <algorithm>

namespace afrlio::tools {

SwitchScore score_switches(const std::vector<std::pair<double, double>>& intervals,
                           const std::vector<ModeSwitch>& switches) {
  SwitchScore out;
  auto answers = [](double t, const std::pair<double, double>& iv) {
    return t >= iv.first - 1.0 && t <= iv.second + 0.5;
  };
  for (const ModeSwitch& s : switches) {
    if (!s.to_radar) continue;
    const bool any = std::any_of(intervals.begin(), intervals.end(),
                                 [&](const auto& iv) { return answers(s.t, iv); });
    out.false_switches += any ? 0 : 1;
  }
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    const auto& [a, b] = intervals[i];
    for (const ModeSwitch& s : switches) {
      if (s.to_radar && answers(s.t, intervals[i])) {
        out.detection.push_back(std::max(0.0, s.t - a));
        break;
      }
    }
    for (const ModeSwitch& s : switches) {
      if (s.to_radar || !(s.t > b)) continue;
      const bool next_first = i + 1 < intervals.size() && intervals[i + 1].first < s.t;
      if (!next_first) out.recovery.push_back(s.t - b);
      break;
    }
  }
  return out;
}

}  // namespace afrlio::tools
