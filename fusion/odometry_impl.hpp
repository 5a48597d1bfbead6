#pragma once
// The state of the odometry front end (fusion/odometry.hpp), shared by odometry.cpp (IMU,
// initialisation, policy, output), odometry_lidar.cpp and odometry_radar.cpp. Not part of the API.
//
// One code path for every method; the policy only decides which residuals enter the filter:
//   lidar_updates(): lio, lrio, afrlio in LiDAR mode;  radar_updates(): rio, lrio, afrlio in radar mode.
// Both maps are kept in every mode that uses their sensor (submap pre-construction, item 7):
// radar static points are inserted at the filter's pose in every mode; in radar mode LiDAR scans
// are still matched against the LiDAR map on a copy of the filter (the "shadow" update) for the
// recovery test, and those that are not smoke-like are inserted at the shadow pose, so the
// LiDAR map stays consistent around the robot and the switch back starts from a matching map.
#include <cstdint>
#include <optional>
#include <vector>

#include "fusion/degradation_detector.hpp"
#include "fusion/deskew.hpp"
#include "fusion/doppler_velocity_model.hpp"
#include "fusion/dynamic_removal.hpp"
#include "fusion/ieskf.hpp"
#include "fusion/lidar_features.hpp"
#include "fusion/lidar_precipitation_filter.hpp"
#include "fusion/odometry.hpp"
#include "fusion/odometry_downsample.hpp"
#include "fusion/odometry_imu_history.hpp"
#include "fusion/odometry_lidar_model.hpp"
#include "fusion/point_to_plane.hpp"
#include "fusion/radar_segmentation.hpp"
#include "fusion/radar_tracks.hpp"
#include "fusion/submap_radar_model.hpp"
#include "fusion/voxel_map.hpp"
#include "fusion/well_conditioned_model.hpp"

namespace afrlio::fusion {

struct Odometry::Impl {
  Impl(const OdometryConfig& config, const Extrinsics& extrinsics);

  // Policy.
  bool uses_lidar() const { return config.method != Method::kRio; }
  bool uses_radar() const { return config.method != Method::kLio; }
  bool lidar_updates() const {
    return config.method == Method::kLio || config.method == Method::kLrio ||
           (config.method == Method::kAfrlio && mode == Mode::kLidar);
  }
  bool radar_updates() const {
    return config.method == Method::kRio || config.method == Method::kLrio ||
           (config.method == Method::kAfrlio && mode == Mode::kRadar);
  }

  // odometry.cpp
  void add_imu(const sensors::ImuSample& sample);
  bool try_initialize();
  void propagate_to(double t);
  void guard_filter();
  FrameEstimate estimate(double t) const;
  // Stamp checks shared by both sensors: false (and counted by the caller) when rejected.
  bool accept_stamp(double t, double& last_t) const;

  // odometry_lidar.cpp
  std::optional<FrameEstimate> add_lidar(const sensors::LidarScan& scan, LidarFrameReport& report);
  void process_lidar(const sensors::LidarScan& scan, LidarFrameReport& report);
  std::size_t gate_lidar_points(const sensors::LidarScan& scan, LidarFrameReport& report);
  void remove_dynamic(const PoseTrajectory* trajectory, double t_end, LidarFrameReport& report);
  void insert_lidar(const NavState& x);

  // odometry_radar.cpp
  std::optional<FrameEstimate> add_radar(const sensors::RadarScan& scan, RadarFrameReport& report);
  void process_radar(const sensors::RadarScan& scan, RadarFrameReport& report);
  // Normalised innovation squared r^T (H P H^T + C)^-1 r of the ego velocity (infinity if S is
  // not positive definite).
  double doppler_nis(const RadarVelocityMeasurement& z) const;
  // The gate with re-admission (OdometryConfig::doppler_readmit_after): true if z is to be used.
  bool gate_doppler(const RadarVelocityMeasurement& z, std::size_t n_static);

  OdometryConfig config;
  Extrinsics extrinsics;
  OdometryCounters counters;
  Mode mode = Mode::kLidar;

  // IMU and filter.
  std::vector<sensors::ImuSample> init_buffer;
  bool have_imu = false;
  sensors::ImuSample last_imu;
  double imu_period = 0.005;  // s, measured at initialisation
  std::optional<Ieskf> filter;
  double t_filter = 0.0;
  NavState last_good_state;
  StateMatrix last_good_covariance = StateMatrix::Identity();
  ImuHistory history{1.0};

  // Maps and models.
  VoxelMap lidar_map;
  VoxelMap radar_map;
  // The current downsampled scan, sensor frame (degeneracy test), in 2 m cells: the kNN is exact
  // whatever the cell, and its 3-6 m searches for far walls visit about a quarter as many cells
  // as in 1 m cells (clear scene: 8% fewer instructions per frame in all, same neighbours).
  VoxelMap scan_map;
  LidarPlaneModel lidar_model;
  RadarSubmapModel radar_model;
  DopplerVelocityModel doppler;
  RadarPreprocessor radar_preprocessor;
  RadarTracker radar_tracker{config.radar.tracking};  // dynamic radar targets across frames
  VoxelDownsampler downsampler;
  NearestToCentroidDownsampler point_downsampler;
  DegradationDetector detector;
  PrecipitationFilter precipitation_filter{config.precipitation};  // validates it

  // The latest radar frame's dynamic points, kept for the next LiDAR scan (equation 2).
  struct DynamicRadar {
    bool valid = false;
    double t = 0.0;
    sensors::RadarScan scan;  // finite points only
    std::vector<int> indices;
    std::vector<int> cluster;
    std::vector<double> radial_speed;
  } dynamic_radar;

  double last_lidar_t;
  double last_radar_t;
  int doppler_rejected_in_row = 0;  // consecutive ego velocities failing the gate
  // LiDAR frames since the last smoke-like one (OdometryConfig::radar_mode_lidar_subspace).
  int frames_since_smoke_like = 1 << 20;
  // The translation directions the last LiDAR update committed in radar mode found degenerate
  // (world frame) and its stamp: the radar submap's residuals are projected off them too.
  DegenerateDirections scene_degenerate;
  double scene_degenerate_t = -1e300;

  // Buffers reused from frame to frame.
  // The scan's finite, in-range points (their input index beside them), then in place the same
  // deskewed, then only the static ones.
  sensors::LidarScan gated;
  std::vector<int> gated_index;
  std::vector<Eigen::Vector3d> scan_ds, world_points;
  LidarFeatures features;  // of the latest scan (only its ratio is used)
  FeatureScratch feature_scratch;
  std::vector<double> degeneracy_returns;  // raw returns per scan_ds point (the degeneracy weights)
  sensors::RadarScan radar_clean;
  std::vector<int> radar_index;
  std::vector<Eigen::Vector3d> radar_static;
};

}  // namespace afrlio::fusion
