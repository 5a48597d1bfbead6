#pragma once
// One row of a run: what the system estimated at a frame and what the truth was.
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "fusion/odometry.hpp"

namespace afrlio::tools {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct FrameRecord {
  double t = 0.0;
  fusion::Mode mode = fusion::Mode::kLidar;
  bool gt_lidar_degraded = false;
  double degradation_score = kNaN;
  int n_lidar = 0, n_lidar_removed = 0;
  int n_radar_static = 0, n_radar_dynamic = 0, n_radar_noise = 0;
  double ego_velocity_error = kNaN;
  // The final estimate: after the pose graph, smoothed over the whole run (final_trajectory.hpp).
  Eigen::Isometry3d T_world_body_est = Eigen::Isometry3d::Identity();
  // What the system gave at the frame's time (the sliding window, causal).
  Eigen::Isometry3d T_world_body_online = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_odom_body = Eigen::Isometry3d::Identity();        // front end
  Eigen::Isometry3d T_world_body_true = Eigen::Isometry3d::Identity();
};

// One GNSS epoch with the back end's verdict and the simulator's truth.
struct GpsRecord {
  double t = 0.0;
  bool fix = false;
  Eigen::Vector3d p_enu = Eigen::Vector3d::Zero();
  bool outlier_gt = false;
  double lambda = kNaN;
  const char* cls = "none";
  double weight = 0.0;
};

}  // namespace afrlio::tools
