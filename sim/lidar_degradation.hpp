#pragma once
// The simulator's ground truth of LiDAR degradation, computed from the noise-free scene for the
// evaluator (../shared/spec/outputs.md: gt_lidar_degraded). Never given to fusion/.
//
// The rule, for one scan (the world's answers to the scan's rays, and the scan's labels):
//  - potential returns: rays whose hard target lies in [min_range, max_range] and would be
//    detected in clear air (P_hard with optical depth 0 at or above the detection threshold);
//  - smoke: degraded when the solid returns the scan actually produced (labels static or dynamic)
//    are fewer than smoke_fraction of the potential returns ("smoke removes most returns");
//  - geometry: with the exact surface normals n_i of the potential returns on static bodies,
//    H = (1/N) sum n_i n_i^T is the point-to-plane information of a translation; its smallest
//    eigenvalue below geometry_min_eigenvalue means a direction of motion is (nearly)
//    unconstrained (a plain tunnel: normals only along y and z, none along the tunnel's axis).
#include <span>

#include <Eigen/Core>

#include "sensors/labels.hpp"
#include "sensors/lidar_echo.hpp"
#include "sensors/ray.hpp"

namespace afrlio::sim {

struct LidarDegradationRule {
  double smoke_fraction = 0.5;            // degraded below half of the clear-air returns
  double geometry_min_eigenvalue = 0.01;  // of H's eigenvalues (they sum to 1)
  int min_potential_returns = 200;        // fewer: the scan sees (nearly) nothing: degraded
};

struct LidarDegradation {
  bool degraded = false;
  bool smoke = false;
  bool geometry = false;
  int potential_returns = 0;
  int solid_returns = 0;
  double min_eigenvalue = 0.0;          // smallest eigenvalue of H
  Eigen::Vector3d weakest_direction = Eigen::Vector3d::Zero();  // its eigenvector, world frame
};

LidarDegradation assess_lidar_degradation(std::span<const sensors::Ray> rays,
                                          std::span<const sensors::RayHit> hits,
                                          const sensors::LidarScanTruth& truth,
                                          const sensors::LidarEchoModel& echo, double min_range,
                                          double max_range, const LidarDegradationRule& rule = {});

}  // namespace afrlio::sim
