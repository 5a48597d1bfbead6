#pragma once
// Switching latencies against the simulator's degradation truth (tests only).
#include <optional>
#include <vector>

#include "odometry_harness.hpp"

namespace afrlio::odometry_test {

// One sustained stretch of truth-degraded scans: [onset, recovery) in time.
struct DegradedSpan {
  double onset = 0.0;     // first degraded scan
  double recovery = 0.0;  // first healthy scan after it
};

// Stretches of at least `min_frames` consecutive degraded scans (isolated blips are ignored);
// gaps shorter than `merge_frames` healthy scans inside a stretch are merged into it.
std::vector<DegradedSpan> degraded_spans(const std::vector<Frame>& frames, int min_frames = 5,
                                         int merge_frames = 5);

// First time at or after t0 in the given mode (nullopt if never).
std::optional<double> first_in_mode(const std::vector<Frame>& frames, double t0, fusion::Mode mode);

// Number of LiDAR-to-radar transitions in the estimate sequence.
int radar_entries(const std::vector<Frame>& frames);

}  // namespace afrlio::odometry_test
