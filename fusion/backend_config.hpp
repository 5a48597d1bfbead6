#pragma once
// Configuration of the back end (paper section III-D): keyframe selection, the Ceres pose graph,
// the odometry-to-ENU alignment and the chi-square GPS gate. Plain structs with documented
// defaults; only tools/ fills them from YAML or the command line.
#include <stdexcept>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace afrlio::fusion {

// How GPS fixes enter the graph (../shared/spec/cli.md, `--gps`).
enum class GpsPolicy {
  kOff,        // no GPS factor at all
  kConstant,   // every fix at its nominal weight (the paper's Constant-GPS)
  kThreshold,  // one chi-square threshold: accept at full weight or reject (Threshold-GPS)
  kAdaptive,   // equations (7)-(8): normal / uncertain (smoothed weight) / abnormal
};

inline const char* to_string(GpsPolicy policy) {
  switch (policy) {
    case GpsPolicy::kOff: return "off";
    case GpsPolicy::kConstant: return "constant";
    case GpsPolicy::kThreshold: return "threshold";
    case GpsPolicy::kAdaptive: return "adaptive";
  }
  return "unknown";
}

inline GpsPolicy parse_gps_policy(std::string_view name) {
  if (name == "off") return GpsPolicy::kOff;
  if (name == "constant") return GpsPolicy::kConstant;
  if (name == "threshold") return GpsPolicy::kThreshold;
  if (name == "adaptive") return GpsPolicy::kAdaptive;
  throw std::invalid_argument("GPS policy '" + std::string(name) +
                              "' is not one of off, constant, threshold, adaptive.");
}

// A frame becomes a keyframe when it moved or turned enough since the last keyframe, or when too
// much time passed. 1 m / 0.1 rad as LIO-SAM and the paper's released code use.
struct KeyframeConfig {
  double min_distance_m = 1.0;
  double min_angle_rad = 0.1;
  double max_interval_s = 5.0;  // bounds the odometry covariance carried by one between-factor
};

// The final smoothing of the whole trajectory after a run (PoseGraph::smoothed_poses): every
// keyframe, every between-factor, every fix with the gate's weight, and the fixes' slow error as
// a Gauss-Markov bias per fix (fusion/factors/gps_bias_factors.hpp).
struct SmoothingConfig {
  int max_iterations = 50;
  // A standalone receiver's error is dominated by the atmosphere's slowly varying delays (tens of
  // seconds and more) and re-converges over seconds after an outage; this share of each axis's
  // reported variance is given to that slow part, the rest is white.
  double gps_correlation_time_s = 30.0;
  double gps_correlated_share = 0.8;
};

// The sliding-window pose graph. The newest `window` keyframes are free; the one just before them
// is held constant (it carries the past: conditioning, an approximation of marginalisation) and
// anything older leaves the Ceres problem, so a solve costs O(window) whatever the run length.
struct GraphConfig {
  int window = 40;         // free keyframes (40 m at the default spacing)
  int max_iterations = 5;  // Levenberg-Marquardt iterations per update (warm-started)
  // The keyframe before the window: held constant (false) or given the marginal prior of the
  // keyframes dropped before it (true, fusion/pose_graph.hpp). Held constant, the window cannot
  // be pulled back after an outage by more than its between-factors flex (tunnel_gnss: the 1.5 m
  // along-track drift of the tunnel stays for the 200 m after it). Marginalised, it can, but the
  // fixes' own errors then reach the trajectory too; measured with `afrlio run --gps adaptive`
  // (APE, constant anchor -> marginalised): tunnel_gnss 0.72 -> 0.81 m, highway_tunnel 1.70 ->
  // 1.21 m, campus_static 0.12 -> 0.49 m (its NLOS-biased fixes), constant policy on tunnel_gnss
  // 1.41 -> 11.4 m. Off by default until the gate copes with biased fixes that pass the test.
  bool marginalise_anchor = false;
  SmoothingConfig smoothing;
};

// Odometry-to-ENU alignment (yaw + translation, 4 DoF: gravity fixes roll and pitch) from the
// first fixes, before any gating.
struct AlignmentConfig {
  double min_travel_m = 30.0;  // antenna travel spanned by the fixes used
  int min_fixes = 10;
  double max_rms_sigma = 3.0;  // a fit whose horizontal RMS exceeds this many sigma_h restarts
};

// The chi-square gate (equations 5-8).
struct GateConfig {
  // Equation (7): 6-DoF chi-square quantiles 95% and 99.9% (../shared/notes/anchors.md).
  double t_min = 12.59;
  double t_max = 22.46;
  // The threshold policy's single threshold: the 99% quantile.
  double t_threshold = 16.81;
  // Equation (8): rho_k = alpha w_k + (1 - alpha) rho_(k-1). With 5 Hz fixes, 0.15 brings the
  // weight from 0 to 0.5 in 4 fixes (0.8 s) and to 0.9 in 14 (2.8 s, about the length of the
  // multipath at a portal), spreading the correction after an outage over seconds. On the
  // synthetic tunnel (tests/pose_graph/test_gps_tunnel.cpp) 0.15 kept the largest correction step
  // at the exit at 1.1 m over 10 seeds against 1.6 m with 0.3 and 1.9 m with 0.5, at the same APE.
  double alpha = 0.15;
  // A gap between considered fixes longer than this is an outage: rho restarts from 0 and the
  // fixes after it stay on probation (weight rho, never a reference) until rho reaches
  // `full_weight_rho` and at least `probation_min_s` passed: multipath near tunnel portals lasts
  // seconds (../shared/spec/scenario.md), and a biased fix must not become the reference. On
  // probation a step between consecutive fixes (chain test above t_max) restarts the ramp.
  double outage_gap_s = 1.0;
  double full_weight_rho = 0.95;
  double probation_min_s = 3.0;
  // Recovery: this many consecutive fixes that fail the test (not normal) but agree with each other
  // (chain test against the previous fix at most t_max) mean the reference itself is wrong (or the
  // odometry drifted beyond its covariance): the newest one becomes the reference, on probation.
  // A trade the gate cannot avoid, since a street canyon's NLOS fixes also agree with each other
  // (measured session 16, adaptive, with recovery disabled against enabled): traffic's canyon is
  // taken after 25 fixes, APE 0.128 m against 0.066 m without recovery (GPS off 0.065 m);
  // campus_static's first fixes are NLOS-biased and become the alignment, and recovery is what
  // lets the inliers back later: acceptance 0.39 against 0.02 (APE 0.005 m either way). It never
  // fires on tunnel_gnss_long (seeds 15-19 bit for bit the same).
  int recovery_fixes = 25;
  // Heading uncertainty of the fused frame: from the geometry of the reference fixes over the last
  // `heading_window_m` of travel, never below the floor.
  double heading_window_m = 200.0;
  double heading_sigma_floor_rad = 1.0e-3;
};

struct BackendConfig {
  GpsPolicy policy = GpsPolicy::kAdaptive;
  KeyframeConfig keyframes;
  GraphConfig graph;
  AlignmentConfig alignment;
  GateConfig gate;
  // Antenna phase centre in the body (IMU) frame: the translation of T_body_antenna.
  Eigen::Vector3d p_body_antenna = Eigen::Vector3d::Zero();
  // Odometry frames kept for GPS association and the gap covariance (10 min at 10 Hz).
  int max_buffered_frames = 6000;
};

// Throws std::invalid_argument naming the first bad field.
inline void validate(const BackendConfig& c) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("BackendConfig: " + what);
  };
  auto num = [](double v) { return std::to_string(v); };
  if (!(c.keyframes.min_distance_m > 0.0))
    fail("keyframes.min_distance_m must be > 0, got " + num(c.keyframes.min_distance_m) + ".");
  if (!(c.keyframes.min_angle_rad > 0.0))
    fail("keyframes.min_angle_rad must be > 0, got " + num(c.keyframes.min_angle_rad) + ".");
  if (!(c.keyframes.max_interval_s > 0.0))
    fail("keyframes.max_interval_s must be > 0, got " + num(c.keyframes.max_interval_s) + ".");
  if (c.graph.window < 2)
    fail("graph.window must be >= 2, got " + std::to_string(c.graph.window) + ".");
  if (c.graph.max_iterations < 1)
    fail("graph.max_iterations must be >= 1, got " + std::to_string(c.graph.max_iterations) + ".");
  const SmoothingConfig& sm = c.graph.smoothing;
  if (sm.max_iterations < 1)
    fail("graph.smoothing.max_iterations must be >= 1, got " + std::to_string(sm.max_iterations) +
         ".");
  if (!(sm.gps_correlation_time_s > 0.0))
    fail("graph.smoothing.gps_correlation_time_s must be > 0, got " +
         num(sm.gps_correlation_time_s) + ".");
  if (!(sm.gps_correlated_share >= 0.0 && sm.gps_correlated_share < 1.0))
    fail("graph.smoothing.gps_correlated_share must be in [0, 1), got " +
         num(sm.gps_correlated_share) + ".");
  if (!(c.alignment.min_travel_m > 0.0))
    fail("alignment.min_travel_m must be > 0, got " + num(c.alignment.min_travel_m) + ".");
  if (c.alignment.min_fixes < 3)
    fail("alignment.min_fixes must be >= 3, got " + std::to_string(c.alignment.min_fixes) + ".");
  if (!(c.alignment.max_rms_sigma > 0.0))
    fail("alignment.max_rms_sigma must be > 0, got " + num(c.alignment.max_rms_sigma) + ".");
  const GateConfig& g = c.gate;
  if (!(g.t_min > 0.0 && g.t_max > g.t_min))
    fail("gate needs 0 < t_min < t_max, got t_min " + num(g.t_min) + ", t_max " + num(g.t_max) +
         ".");
  if (!(g.t_threshold > 0.0)) fail("gate.t_threshold must be > 0, got " + num(g.t_threshold) + ".");
  if (!(g.alpha > 0.0 && g.alpha < 1.0))
    fail("gate.alpha must be in (0, 1), got " + num(g.alpha) + ".");
  if (!(g.outage_gap_s > 0.0))
    fail("gate.outage_gap_s must be > 0, got " + num(g.outage_gap_s) + ".");
  if (!(g.full_weight_rho > 0.0 && g.full_weight_rho <= 1.0))
    fail("gate.full_weight_rho must be in (0, 1], got " + num(g.full_weight_rho) + ".");
  if (!(g.probation_min_s >= 0.0))
    fail("gate.probation_min_s must be >= 0, got " + num(g.probation_min_s) + ".");
  if (g.recovery_fixes < 2)
    fail("gate.recovery_fixes must be >= 2, got " + std::to_string(g.recovery_fixes) + ".");
  if (!(g.heading_window_m > 0.0))
    fail("gate.heading_window_m must be > 0, got " + num(g.heading_window_m) + ".");
  if (!(g.heading_sigma_floor_rad > 0.0))
    fail("gate.heading_sigma_floor_rad must be > 0, got " + num(g.heading_sigma_floor_rad) + ".");
  if (!c.p_body_antenna.allFinite()) fail("p_body_antenna must be finite.");
  if (c.max_buffered_frames < 16)
    fail("max_buffered_frames must be >= 16, got " + std::to_string(c.max_buffered_frames) + ".");
}

}  // namespace afrlio::fusion
