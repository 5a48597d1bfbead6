#pragma once
// How the front end's mode switches answer the simulator's degraded intervals (metrics.json
// `degradation`): detection delay, recovery delay, false switches.
#include <cstddef>
#include <utility>
#include <vector>

namespace afrlio::tools {

struct ModeSwitch {
  double t = 0.0;
  bool to_radar = false;  // false: back to LiDAR
};

struct SwitchScore {
  std::vector<double> detection;  // per answered interval: switch to radar - interval start (>= 0)
  std::vector<double> recovery;   // per interval recovered from: switch back - interval end
  int false_switches = 0;         // switches to radar that answer no interval
};

// intervals: [start, end], sorted and disjoint; switches in time order.
// - A switch to radar answers an interval when it comes between 1 s before its start and 0.5 s
//   after its end; the first such switch gives the interval's detection delay.
// - The first switch back to LiDAR after an interval's end gives its recovery delay, unless the
//   next interval starts before that switch: the system then stayed in radar mode through both,
//   and the switch back answers the later one (tunnel_gnss: one-frame intervals before the tunnel
//   would otherwise count the 39 s to the switch back after it).
SwitchScore score_switches(const std::vector<std::pair<double, double>>& intervals,
                           const std::vector<ModeSwitch>& switches);

}  // namespace afrlio::tools
