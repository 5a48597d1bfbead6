#pragma once
// LiDAR degradation detection (issue 6, item 6; paper section III-C) with hysteresis.
// A LiDAR frame is degraded when any of these fails:
//   points:   the downsampled scan keeps at least min_points voxels (a blackout leaves none; a
//             smoke shell collapses into a few hundred voxels around the sensor);
//   near:     at most max_near_ratio of the points lie within near_range of the sensor (a dense
//             obscurant answers the beams from a shell of spurious near returns, anchors.md);
//   features: edge + planar points are at least min_feature_ratio of the cloud (the paper's test:
//             "when the proportion of feature points consistently drops below one percent");
//   matches:  at least min_match_ratio of the downsampled scan finds a plane in the LiDAR map
//             (off by default: an immature map at the start matches little as well);
//   geometry: the smallest eigenvalue of (1/N) sum n n^T over the matched normals (the
//             translation part of the point-to-plane information, unweighted) is at least
//             min_normalized_eigenvalue (a plain tunnel: the normals are all across its axis, so
//             nothing constrains motion along it). The simulator's truth uses the same measure on
//             the true normals with 0.01 (sim/lidar_degradation.hpp).
// The switch to radar happens after frames_to_degrade consecutive degraded frames, the switch
// back after frames_to_recover consecutive healthy ones: no chattering.
#include <cstddef>

#include <Eigen/Core>

#include "fusion/odometry.hpp"

namespace afrlio::fusion {

// What one LiDAR frame says about itself.
struct DegradationEvidence {
  std::size_t points = 0;          // downsampled scan (occupied voxels)
  double near_ratio = 0.0;         // points within near_range / points
  double feature_ratio = 0.0;      // edge + planar points / points
  double match_ratio = 0.0;        // matched / downsampled points
  double min_normalized_eigenvalue = 0.0;
};

struct DegradationVerdict {
  bool frame_degraded = false;  // this frame alone
  double score = 0.0;           // 0 healthy .. 1 degraded; 0.5 at a threshold
  bool degraded = false;        // the hysteresis state after this frame
  bool changed = false;         // the state changed with this frame
};

// Smallest eigenvalue of the translation block [dp] of a 6x6 [dtheta dp] information matrix,
// divided by the block's trace (0 when the block is zero or not finite).
double min_normalized_translation_eigenvalue(const Eigen::Matrix<double, 6, 6>& information);
// Smallest eigenvalue of a 3x3 scatter matrix divided by its trace (0 when zero or not finite).
double min_normalized_eigenvalue(const Eigen::Matrix3d& scatter);

class DegradationDetector {
 public:
  // Throws std::invalid_argument on a bad config.
  explicit DegradationDetector(const DegradationConfig& config = {});

  // The per-frame test and the hysteresis step.
  DegradationVerdict update(const DegradationEvidence& evidence);
  // The per-frame test alone (does not change the state).
  DegradationVerdict assess(const DegradationEvidence& evidence) const;

  bool degraded() const { return degraded_; }
  void reset();
  const DegradationConfig& config() const { return config_; }

 private:
  DegradationConfig config_;
  bool degraded_ = false;
  int run_ = 0;  // consecutive frames disagreeing with the current state
};

}  // namespace afrlio::fusion
