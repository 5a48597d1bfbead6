#pragma once
// The dynamic-aware multimodal odometry front end (the paper's section III-C): IMU-driven IESKF
// coupled with LiDAR or radar scan-to-map, switching on LiDAR degradation with pre-built
// submaps. One code path for every method; the method is a policy (../shared/spec/cli.md):
//   lio:    LiDAR residuals only (radar unused);
//   rio:    radar residuals and the Doppler ego velocity only (LiDAR unused);
//   lrio:   both residual sets in every update;
//   afrlio: LiDAR by default, radar while the LiDAR is degraded; radar-assisted removal of
//           dynamic LiDAR points in every mode.
// Takes measurements only (sensors/measurements.hpp), nothing the simulator knows.
#include <cstdint>
#include <memory>
#include <numbers>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fusion/ieskf_config.hpp"
#include "fusion/lidar_precipitation_filter.hpp"
#include "fusion/preprocess_config.hpp"
#include "fusion/submap_radar_model.hpp"
#include "sensors/measurements.hpp"

namespace afrlio::fusion {

enum class Method : std::uint8_t { kAfrlio, kLio, kRio, kLrio };
enum class Mode : std::uint8_t { kLidar, kRadar };

// Calibrated extrinsics T_body_sensor (the IMU is the body).
struct Extrinsics {
  Eigen::Isometry3d T_body_lidar = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_body_radar = Eigen::Isometry3d::Identity();
};

// Degradation detection (issue 6, item 6): the paper's feature test and a geometric one, with
// hysteresis in both directions.
struct DegradationConfig {
  double min_feature_ratio = 0.01;      // the paper: feature points below 1% of the cloud
  // Smallest eigenvalue of (1/N) sum n n^T of the scan's fitted normals less their fit noise
  // (OdometryConfig::degeneracy_from_scan), the simulator's truth's measure on the true normals,
  // with its threshold.
  double min_normalized_eigenvalue = 0.01;
  int frames_to_degrade = 3;            // consecutive degraded LiDAR frames before a switch
  int frames_to_recover = 10;           // consecutive healthy frames before switching back
  int min_points = 500;                 // fewer occupied voxels in the downsampled scan: degraded
  // Share of the downsampled scan that finds a plane in the LiDAR map; 0: off (an immature map
  // at the start matches little too; fusion/degradation_detector.hpp).
  double min_match_ratio = 0.0;
  // Spurious near returns: a dense obscurant answers every beam from a shell a metre or two from
  // the sensor (anchors.md, Hahner et al.); more than max_near_ratio of the points within
  // near_range of the sensor is degraded.
  double near_range = 2.5;       // m (inside the VLP-16's nearest ground ring at 0.7 m height)
  // 0.5: the simulator's truth calls smoke degrading once it removes half of the clear-air
  // returns; at 0.2 the front end entered radar mode 1.4 s early and left it 2.5 s late.
  double max_near_ratio = 0.5;
};

// Gates on the LiDAR input and the scan downsampling.
struct LidarInputConfig {
  double min_range = 1.0;        // m; closer returns are dropped (the VLP-16's blind range)
  double max_range = 100.0;      // m
  double scan_leaf_size = 0.5;   // m, scan voxel (FAST-LIO2)
  double time_slack = 0.01;      // s; a point time outside [-slack, span + slack] is dropped
  double max_radar_age = 0.3;    // s; an older radar frame is not used for dynamic removal
  bool deskew = true;            // motion compensation with the IMU (off: an ablation)
  // A map leaf keeps the first point it received. VoxelMap keeps the point nearest the leaf
  // centre instead, which pulls a surface towards the leaf centres by the extreme of its noise
  // (measured: yaw drifted at rest with it, by 0.16 deg in 1 s with a 0.3 m scan leaf).
  bool map_first_wins = true;
  // Downsampling keeps, per voxel, the measured point nearest the centroid (true) or the
  // centroid itself as FAST-LIO2 does (false); fusion/odometry_downsample.hpp says why.
  bool keep_measured_points = false;
};

struct OdometryConfig {
  Method method = Method::kAfrlio;
  ImuNoise imu_noise;
  IteratedUpdateConfig update;
  // 8 nearest neighbours per plane, not FAST-LIO2's 5: on a VLP-16 the five nearest map points of
  // a far point are often one ring (one elevation from one pose) bending round a corner of a
  // building, a horizontal polyline that passes the two-direction test with a vertical normal;
  // its residual then measures the point's height above that ring, which changes with the
  // robot's distance, and pulls the position back while the car accelerates (tunnel_gnss, GPS
  // off: 1.4 m of x error in the first 4 s of motion, end drift 5.95% with k = 5, 1.55% with
  // k = 8; clear-scene LIO APE 0.010 -> 0.003 m). Eight neighbours within sqrt(5) m reach the
  // next ring at 35 m (1.2 m apart).
  // And a neighbourhood within 1 deg of elevation as seen from the sensor (half the VLP-16's
  // 2 deg ring spacing) is rejected: one ring of the map seen edge-on (a corner polyline, or
  // far ground along one ring) whose plane carries the ring's height, not a surface's. Such
  // planes, one or two per scan at 20-35 m, outweighed the near ground on pitch through their
  // lever arm: the smoke scene's LiDAR phase pitched 0.1-0.23 deg while accelerating (z drift
  // 0.09 m in 30 s), within 0.03 deg with the test; tunnel_gnss end drift (GPS off) lio
  // 5.95% -> 0.67%, afrlio 4.5% -> 0.21%.
  PointToPlaneConfig point_to_plane{.neighbours = 8, .min_elevation_spread = std::numbers::pi / 180.0};
  // The degeneracy test's neighbourhoods within the scan keep five: its threshold
  // (DegradationConfig::min_normalized_eigenvalue) is calibrated on them, and with eight the
  // scan's own far walls lose their normals (clear scene: a false switch at 8.8 s).
  int degeneracy_neighbours = 5;
  DopplerVelocityConfig doppler;
  VoxelMapConfig lidar_map;
  VoxelMapConfig radar_map{1.0, 2, 150.0, 10.0};
  StaticInitConfig init;
  RadarPreprocessConfig radar;
  DynamicRemovalConfig dynamic_removal;
  LidarFeatureConfig features;
  DegradationConfig degradation;
  LidarInputConfig lidar_input;
  // Snowflake returns removed right after the input gates (fusion/lidar_precipitation_filter.hpp).
  PrecipitationFilterConfig precipitation;
  // A LiDAR map neighbourhood is a plane only if it spans two directions: middle / largest
  // eigenvalue of its covariance at least this (fusion/odometry_lidar_model.hpp). 0.3: the
  // thin two-ring patches of far walls (ratio 0.1-0.3) tilt their normals with the range noise
  // and bias pitch (clear scene: end drift 0.99% of the distance at 0.1, 0.15% at 0.3).
  double lidar_min_planarity = 0.3;
  // The degeneracy test's normals come from neighbourhoods down to this ratio: they only need
  // to say which way a surface faces, and far walls are what constrains a long corridor.
  double degeneracy_min_planarity = 0.1;
  // The degeneracy test's normals are fitted within the scan itself (true) or taken from the
  // map matches of the update (false); the map lags: entering a tunnel, the walls ahead are not
  // mapped yet while the structures behind still are (fusion/odometry_lidar_model.hpp).
  bool degeneracy_from_scan = true;
  int degeneracy_stride = 3;  // every 3rd scan point is fitted for it (the kNN cost)
  // Far walls and the truth's weighting (fusion/degeneracy_evidence.hpp): a point at least
  // degeneracy_far_range away whose five scan neighbours make no plane (a far wall sampled along
  // one ring) is fitted again to degeneracy_wide_neighbours scan points within
  // degeneracy_wide_angle * range (the rings above and below), and every normal is weighted by
  // the raw returns in its scan voxel, as the truth counts every return. Without them the open
  // road before tunnel_gnss's portal read ~0 along the road while the truth said 0.022 (a false
  // switch to radar 9.7-13.2 s). degeneracy_map_assist: far points neither fit finds take their
  // plane from the LiDAR map (off: it found none there once the wide fit ran).
  double degeneracy_far_range = 20.0;  // m
  int degeneracy_wide_neighbours = 16; // 0: off
  double degeneracy_wide_angle = 0.06; // rad
  bool degeneracy_weight_by_returns = true;
  bool degeneracy_map_assist = false;
  // Healthy if either the scatter above or the unweighted five-neighbour scan-only one (the test
  // before the far-wall fit) says so: weighted by returns, the smoke scene's approach (6-10 s,
  // the LiDAR sees little along the road but the smoke front, the truth counts the hidden walls
  // behind it) read 0.001-0.009 (a false switch), the scan-only one 0.01-0.02.
  bool degeneracy_keep_scan_only = true;
  // A scan voxel weighs at most this many raw returns in the weighted scatter. A surface's
  // returns per 0.5 m voxel grow as 1/range^2 (VLP-16: 0.2 deg azimuth, 2 deg rings: ~5 at 20 m,
  // ~30 at 8 m, hundreds within 3 m), so one near surface outweighs the scene: on traffic
  // (16.9-17.1 s) a truck overtaking alongside, outside the radar's view until it pulls ahead
  // and so not removed as dynamic (15% of the returns within 2.5 m), made the road's direction
  // read 0.006-0.009 against its lateral normals (the truth, counting static bodies only, 0.016)
  // and caused a false radar spell (17.1-18.5 s); capped at 30 (surfaces within ~8 m weigh as at
  // 8 m) it reads 0.010-0.012 and the tunnel and smoke switches are unchanged.
  double degeneracy_max_returns = 30.0;
  // The degeneracy normals checked against the scan voxels' raw returns: a point whose own voxel
  // holds enough of them takes its normal from them, and a dense point's neighbourhood plane
  // stands only if the returns of its voxels lie on it. The voxel centroids of two surfaces can make a plane
  // neither is (a wall's foot: fusion/degeneracy_evidence.hpp; mixed_dynamic's corridor read
  // 0.013 by the median against the truth's < 1e-3). Needs the centroid downsampler (not
  // keep_measured_points).
  bool degeneracy_leaf_fit = true;
  // Add the fitted plane's own uncertainty (from its neighbour count and extent) to each
  // point-to-plane residual's variance (fusion/odometry_lidar_model.hpp).
  bool lidar_plane_uncertainty = true;
  // afrlio in radar mode keeps the LiDAR's point-to-plane update restricted to its
  // well-conditioned subspace (fusion/well_conditioned_model.hpp): translation directions whose
  // normalised eigenvalue of the update's information is below lidar_subspace_min_eigenvalue are
  // projected out (a tunnel's axis), the rest (lateral, vertical, attitude) still registers; the
  // radar submap's residuals are projected off the same directions (they see the same walls,
  // and their neighbourhood means lag behind the detections ahead), so the Doppler ego velocity
  // alone observes the axis. tunnel_gnss (GPS off): APE 0.658 -> 0.032 m (lrio 0.576).
  // Only while the degradation is geometric: a frame with the smoke signs (too few voxels, near
  // returns, features or map matches below their thresholds; DegradationConfig) keeps the LiDAR
  // out, and so do the next DegradationConfig::frames_to_recover frames after one.
  bool radar_mode_lidar_subspace = true;
  double lidar_subspace_min_eigenvalue = 0.01;
  // The LiDAR scan's degenerate directions apply to radar frames up to this long after it (s):
  // three LiDAR periods, so one late or skipped scan does not let the radar back along the axis.
  double lidar_subspace_max_age = 0.3;
  RadarMatchConfig radar_match;
  // The Doppler ego velocity is used only if its innovation passes this chi-square gate
  // (3 dof, 99.9%) against the prediction; a frame dominated by moving targets fails it.
  double doppler_chi2_gate = 16.27;
  // After this many consecutive gate failures the filter, not the sensor, is taken to be wrong
  // (a moving crowd fails a few frames; an accurate ego velocity that fails every frame means
  // the filter's attitude / velocity covariance is overconfident, e.g. after a LiDAR map that
  // pinned a wrong tilt): the rotation and velocity blocks of P are scaled by NIS / gate
  // (a fading-memory inflation, at most doppler_readmit_max_inflation on the variances) and the
  // measurement is used, but only if the ego velocity itself is tight (its largest standard
  // deviation at most doppler_readmit_max_sigma: a frame with few static returns, e.g. past the
  // last structure in view, is not trusted over the filter). 0: never re-admit.
  int doppler_readmit_after = 5;
  double doppler_readmit_max_sigma = 0.1;       // m/s
  // ... and only from at least this many static detections (3 fit a 3-dof velocity exactly,
  // with a meaningless zero-residual covariance: past the last structure in view).
  int doppler_readmit_min_points = 20;
  double doppler_readmit_max_inflation = 100.0;  // variance factor per re-admission
  // An IMU interval longer than this many nominal sample periods is a gap (counted).
  double imu_gap_periods = 5.0;
  // Scans and frames whose stamp is older than the filter's time by more than this are stale.
  double max_stamp_lag = 0.05;  // s
};

// What the front end did with one radar frame (per input point, same order).
struct RadarFrameReport {
  double t = 0.0;
  std::vector<std::uint8_t> point_class;  // 0 static, 1 dynamic, 2 noise
  bool ego_velocity_valid = false;
  Eigen::Vector3d v_radar = Eigen::Vector3d::Zero();  // ego velocity, radar frame
  Eigen::Matrix3d v_radar_cov = Eigen::Matrix3d::Zero();
  std::size_t n_static = 0, n_dynamic = 0, n_noise = 0;
  int matched = 0;                 // scan-to-submap residuals used
  bool doppler_used = false;       // the ego velocity entered the update
  bool update_applied = false;     // the radar update changed the filter
};

// What the front end did with one LiDAR scan (per input point, same order).
struct LidarFrameReport {
  double t = 0.0;                        // scan end
  std::vector<std::uint8_t> removed;     // 1: removed as dynamic (equation 2)
  std::size_t points_in = 0, points_removed = 0, points_dropped = 0;  // dropped: NaN, range
  std::size_t points_precipitation = 0;  // removed as snowflake returns (OdometryConfig::precipitation)
  double feature_ratio = 0.0;            // feature points / cloud
  double min_normalized_eigenvalue = 0.0;
  double degradation_score = 0.0;        // 0 healthy .. 1 degraded
  bool degraded = false;                 // this frame alone
  std::size_t points_used = 0;           // after downsampling: what the update matched
  int matched = 0;                       // point-to-plane residuals of the last linearisation
  double match_ratio = 0.0;              // matched / points_used
  double near_ratio = 0.0;               // points within DegradationConfig::near_range / points
  bool update_applied = false;           // the LiDAR update changed the filter
  // Translation directions projected out of the update (OdometryConfig::radar_mode_lidar_subspace).
  int degenerate_directions = 0;
};

// The front end's estimate at one frame.
struct FrameEstimate {
  double t = 0.0;
  Mode mode = Mode::kLidar;
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 6> pose_cov = Eigen::Matrix<double, 6, 6>::Identity();  // [rot, pos]
  bool valid = true;  // false while initialising
};

// Counters of what the front end rejected or could not use.
struct OdometryCounters {
  std::uint64_t imu_rejected = 0;       // out-of-order or duplicate stamps
  std::uint64_t imu_gaps = 0;           // gaps longer than 5 sample periods
  std::uint64_t lidar_rejected = 0, radar_rejected = 0;  // stale or duplicate stamps
  std::uint64_t lidar_empty = 0, radar_empty = 0;
  std::uint64_t nan_points = 0;
  std::uint64_t switches = 0;
  std::uint64_t lidar_errors = 0, radar_errors = 0;  // a stage threw: the frame was skipped
  std::uint64_t doppler_rejected = 0;   // ego velocities failing the chi-square gate
  std::uint64_t doppler_readmitted = 0; // of those, re-admitted with an inflated P (doppler_readmit_after)
  std::uint64_t filter_resets = 0;      // the filter went non-finite and was restored
};

class Odometry {
 public:
  Odometry(const OdometryConfig& config, const Extrinsics& extrinsics);
  ~Odometry();
  Odometry(const Odometry&) = delete;
  Odometry& operator=(const Odometry&) = delete;

  // Measurements must arrive in time order (a LiDAR scan at its last firing's stamp).
  void add_imu(const sensors::ImuSample& sample);
  // Each returns the estimate at the measurement's stamp once initialised.
  std::optional<FrameEstimate> add_lidar(const sensors::LidarScan& scan,
                                         LidarFrameReport* report = nullptr);
  std::optional<FrameEstimate> add_radar(const sensors::RadarScan& scan,
                                         RadarFrameReport* report = nullptr);

  Mode mode() const;
  bool initialized() const;
  const OdometryCounters& counters() const;
  // The maps (memory stays bounded: cells far from the robot are deleted).
  std::size_t lidar_map_size() const;
  std::size_t radar_map_size() const;
  std::size_t map_memory_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace afrlio::fusion
