#pragma once
// Configuration of the point-cloud pre-processing (paper section III-B) as plain structs with
// documented defaults. Only tools/ fills them from YAML; fusion never reads a file.
// Defaults are chosen for the paper's sensors (anchors.md): a 4D radar with about 0.05 m/s Doppler
// noise, +-75 x +-15 deg field of view, 10 Hz; a VLP-16 with +-3 cm range noise; body (IMU) origin
// 0.3 m above the ground.
#include <cstdint>
#include <limits>

namespace afrlio::fusion {

// Radar ego velocity from Doppler (REVE-style: anchors.md "Radar ego velocity").
struct EgoVelocityConfig {
  // Gates on which detections take part in the estimate (all detections are still segmented).
  double min_range = 1.0;            // m
  double max_range = 200.0;          // m
  double max_azimuth_deg = 76.0;     // |azimuth| gate: the paper's radar is +-75 deg
  double max_elevation_deg = 16.0;   // |elevation| gate: the paper's radar is +-15 deg
  double min_snr_db = -std::numeric_limits<double>::infinity();  // no SNR gate by default
  int min_points = 5;                // fewer gated detections: no estimate

  // RANSAC on 3-point minimal samples, adaptive iteration count
  // N = log(1 - confidence) / log(1 - w^3), w the best inlier ratio so far.
  double inlier_threshold = 0.15;    // |doppler + u . v| gate, m/s (REVE: 0.15)
  double ransac_confidence = 0.999;
  int ransac_min_iterations = 8;
  int ransac_max_iterations = 200;
  double min_inlier_ratio = 0.0;     // consensus below this share of gated points: no estimate
  int refinement_passes = 3;         // least squares on the inliers, re-gated, at most this often

  // Covariance (H^T H)^-1 sigma^2, sigma from the inlier residuals, floored.
  double min_sigma = 0.01;           // m/s

  // Ill-conditioned geometry: reject when cond(H^T H) or its smallest eigenvalue is out of range.
  double max_condition_number = 1.0e3;
  double min_eigenvalue = 1.0e-3;    // sum over inliers of (u . e_min)^2

  // Standstill: when the median |doppler| of the gated detections is below this, v = 0.
  double standstill_doppler = 0.05;  // m/s (REVE: 0.05)

  // Guard against a moving object that fills the view (a bus alongside: more detections than the
  // static scene, so RANSAC's largest consensus is the bus). When RadarPreprocessor::process is
  // given a predicted velocity (the filter's, mapped with body_to_radar_velocity) and the RANSAC
  // estimate is more than prior_gate from it, the estimate is re-seeded from the detections within
  // prior_inlier_gate of the prediction and refined by least squares (re-gated with
  // inlier_threshold) on them. 0 disables. (Measured: traffic.yaml, a bus alongside, 9 m/s errors
  // without; tests/preprocess_world.)
  double prior_gate = 1.0;           // m/s
  double prior_inlier_gate = 0.5;    // m/s
};

// Textbook DBSCAN (Ester et al. 1996) on positions, optionally with a Doppler gate in the
// neighbourhood predicate: |p_i - p_j| <= eps and |s_i - s_j| <= eps_speed.
struct DbscanConfig {
  // m: neighbouring detections of one target are a resolution cell apart, about 0.35 m (1 deg
  // azimuth) by 0.7 m (2 deg elevation) at 20 m, 0.5 m by 1.05 m at 30 m.
  double eps = 1.2;
  // The neighbourhood counts the point itself. A pedestrian may give only two or three radar
  // detections, so two points that agree in position and Doppler already form a cluster.
  int min_points = 2;
  // m/s on the ego-compensated radial speed; infinity disables it. Neighbours on one rigid body
  // differ by |v_target| times their angular separation (a car at 10 m/s, 0.8 m apart at 8 m: 1 m/s).
  double eps_speed = 1.0;
};

// Static / dynamic / noise split of a radar scan (equation 1).
struct RadarSegmentationConfig {
  // A detection is static when |doppler + u . v_radar| is at most this (m/s).
  double static_gate = 0.15;
  DbscanConfig dbscan;
  // A DBSCAN cluster is dynamic when it is Doppler-consistent: one target velocity v_t explains
  // its compensated radial speeds, s_i = u_i . v_t, with an RMS residual of at most
  // max_speed_spread (v_t by least squares, ridge-regularised by velocity_fit_ridge for clusters
  // seen under a small angle; for fewer than 3 points, the spread about the mean), and its mean
  // |s_i| is at least min_cluster_speed. Inconsistent clusters are split into consistent parts.
  double max_speed_spread = 0.3;    // m/s
  double velocity_fit_ridge = 1e-2;
  double min_cluster_speed = 0.15;  // m/s
  int min_cluster_points = 2;
  // False points under the ground (multipath ghosts) are noise. The ground is the plane
  // z_body = ground_z_body; a detection is under it when its body-frame z is below
  // ground_z_body - (ground_margin + range * sin(ground_elevation_tolerance_deg)).
  bool remove_under_ground = true;
  double ground_z_body = -0.3;  // m: the body origin rides 0.3 m above the ground
  double ground_margin = 0.3;   // m
  double ground_elevation_tolerance_deg = 1.5;  // about the radar's elevation noise
};

struct RadarPreprocessConfig {
  EgoVelocityConfig ego;
  RadarSegmentationConfig segmentation;
  // RANSAC draws come from a generator seeded per frame from this seed and the frame stamp.
  std::uint64_t seed = 0x5eedu;
};

// Radar-assisted removal of dynamic LiDAR points (equation 2), in the body axes of the scan end.
struct DynamicRemovalConfig {
  // Equation (2): a LiDAR point within epsilon of a radar dynamic point is dynamic.
  double epsilon = 0.6;  // m
  // Cluster extent: a vertical column around the radar cluster, its horizontal radius the
  // cluster's own plus horizontal_margin + speed_margin_time * |radial speed|, from the local
  // ground up to max(cluster top + vertical_margin, ground + min_object_height).
  bool use_cluster_extent = true;
  // Tuned on the real simulator (tests/preprocess_world; with the three latest radar frames):
  // 0.5 m / 0.1 s removed 0.87-0.94 of the moving-actor points in the radar's view, 0.8 m /
  // 0.2 s 0.89-0.96, the static points removed staying under 0.3%.
  double horizontal_margin = 0.8;   // m: a pedestrian is about 0.6 m deep, plus its own motion
  double speed_margin_time = 0.2;   // s: one LiDAR sweep and the radar frames' age
  double vertical_margin = 0.3;     // m
  double min_object_height = 2.0;   // m above the local ground
  // Radial motion of the target between the radar stamp and the LiDAR scan end (the Doppler
  // gives the radial component exactly) is applied when aligning radar points.
  bool predict_radial_motion = true;
  // Ground restoration: removed points less than this above the local ground are kept.
  bool restore_ground = true;
  // m: a ground return at beam elevation e has height noise sigma_range * sin(e), under 1 cm for
  // the VLP-16 (3 cm, e <= 15 deg); the margin is for the local ground estimate. (0.08 kept the
  // feet and ankles of pedestrians: 4% of their points in crowd.yaml.)
  double ground_restore_height = 0.05;
  double ground_z_body = -0.3;          // nominal ground plane, body frame
  double ground_search_band = 0.3;      // m: candidates for the local ground, around the nominal
  double ground_search_ring = 1.0;      // m: width of the annulus around the column searched for ground
  int min_ground_points = 5;            // fewer: the nominal ground is used
};

// Edge and planar points along each ring (LOAM-style smoothness on a metric window).
struct LidarFeatureConfig {
  // Half-window along the ring: grown from min_half_points until it spans half_window_length
  // (m), capped at max_half_points.
  int min_half_points = 3;
  int max_half_points = 40;
  double half_window_length = 0.5;  // m
  // Smoothness c = |m_L + m_R - 2 x_c| / |m_R - m_L| (m_L, m_R the half-window means, x_c the
  // mean of the point and its two neighbours); for two straight arms meeting at angle theta,
  // c = cot(theta / 2). With 3 cm range noise and 0.5 m half windows, c of a plane has a spread
  // of about 0.07.
  double edge_threshold = 0.5;     // c above: edge (a turn of more than about 53 deg)
  double planar_threshold = 0.25;  // c below: planar (a turn of less than about 28 deg)
  // Neighbours are contiguous when the azimuth step is at most max_azimuth_gap_deg and the
  // range step at most max(range_jump_abs, range_jump_rel * range).
  double max_azimuth_gap_deg = 0.6;  // VLP-16 step is 0.2 deg at 10 Hz
  double range_jump_abs = 0.3;       // m
  double range_jump_rel = 0.05;
  double min_range = 1.0;            // m
  double max_range = 100.0;          // m
};

}  // namespace afrlio::fusion
