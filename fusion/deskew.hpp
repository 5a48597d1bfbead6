#pragma once
// LiDAR motion compensation and radar-to-LiDAR time alignment (paper III-B, "High-frequency IMU
// data are used to align the radar frame with the LiDAR frame through backward propagation").
// Every LiDAR point, fired at t_start + point.time from the pose T_world_body(t), is moved to the
// LiDAR frame at the scan end:
//   x_end = (T_world_body(t_end) T_body_lidar)^-1 T_world_body(t) T_body_lidar x.
// A radar frame stamped t_radar goes to the same target frame the same way (the paper's released
// code applies this delta in the inverse direction; see reference-code.md):
//   T_lidar(t_end)_radar(t_radar) = (T_world_body(t_end) T_body_lidar)^-1 T_world_body(t_radar) T_body_radar.
#include <functional>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fusion/imu_integrator.hpp"
#include "sensors/measurements.hpp"

namespace afrlio::fusion {

// Any source of body poses in a fixed (world) frame.
using PoseAtTime = std::function<Eigen::Isometry3d(double t)>;

// Deskews scan into out (resized to the scan; same order and fields, only x, y, z change) in the
// LiDAR frame at scan.t_end. Non-finite points pass through unchanged. The trajectory must cover
// the scan's point times (extrapolation as PoseTrajectory allows); throws std::invalid_argument
// otherwise. The PoseTrajectory overload is the fast path: the exact map at nodes 50 us apart,
// linear in between (error below 1e-7 m at 100 m and 1 rad/s), no allocation per point.
void deskew_scan(const sensors::LidarScan& scan, const PoseTrajectory& trajectory,
                 const Eigen::Isometry3d& T_body_lidar, std::vector<sensors::LidarPoint>& out);
// The same in place (the front end's path: no second copy of the scan per frame).
void deskew_scan(sensors::LidarScan& scan, const PoseTrajectory& trajectory, const Eigen::Isometry3d& T_body_lidar);
void deskew_scan(const sensors::LidarScan& scan, const PoseAtTime& T_world_body,
                 const Eigen::Isometry3d& T_body_lidar, std::vector<sensors::LidarPoint>& out);

// The rigid transform taking radar-frame points at t_radar to the LiDAR frame at t_lidar.
Eigen::Isometry3d T_lidar_radar(const PoseAtTime& T_world_body, double t_radar, double t_lidar,
                                const Eigen::Isometry3d& T_body_radar,
                                const Eigen::Isometry3d& T_body_lidar);

// A radar dynamic point placed in the LiDAR frame at the LiDAR scan end.
struct DynamicRadarPoint {
  Eigen::Vector3d p_lidar = Eigen::Vector3d::Zero();
  int cluster = -1;           // dynamic cluster id of the radar segmentation
  double radial_speed = 0.0;  // ego-compensated radial speed of the target, m/s
};

// Places the radar dynamic points (indices into radar.points, with their cluster and radial
// speed) in the LiDAR frame given T_lidar_radar from the function above. When dt_radial is not
// zero each point is also moved by its known radial motion, u * radial_speed * dt_radial
// (dt_radial = t_lidar - t_radar), the part of the target's motion the Doppler measures.
std::vector<DynamicRadarPoint> align_radar_points(const sensors::RadarScan& radar,
                                                  std::span<const int> indices,
                                                  std::span<const int> cluster,
                                                  std::span<const double> radial_speed,
                                                  const Eigen::Isometry3d& T_lidar_radar,
                                                  double dt_radial);

}  // namespace afrlio::fusion
