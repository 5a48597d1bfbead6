#pragma once
// The back end of the paper's section III-D: keyframes from the odometry, a sliding-window Ceres
// pose graph, the odometry-to-ENU alignment and the chi-square GPS gate with smoothed weights.
//
// Frames: "odom" is the front end's (IESKF) world frame; "world" is the graph's frame, equal to
// odom at the first keyframe and corrected by GPS afterwards; "enu" is the GNSS local frame.
// The graph never writes into the front end: every frame's estimate is
//   T_world_body = T_world_odom() * T_odom_body,
// with the correction T_world_odom taken from the newest keyframe after each solve, so the filter
// state never jumps.
//
// Per fix (equations 5-9):
//   e = [ p_ref + R_wo (p_ant,odom(t_k) - p_ant,odom(t_r)) - p_gps,world(t_k) ;
//         R_wo v_odom(t_k) - v_gps(t_k) ]
// with r the reference fix (the last trusted one: see gps_gate.hpp), p_ref the graph's current
// estimate of the antenna at t_r and R_wo the graph's current correction of r's keyframe: the
// paper's dp_RLIO - dp_GPS with the reference end of dp_GPS taken from the graph (the fixes around
// r averaged) instead of one raw fix, whose error (a mild multipath fix passing as normal) would
// bias every test after it, across a whole tunnel. A = the odometry drift covariance from r to k
// (buffered increments, grown over any gap) mapped through the lever arm and the velocity's
// rotation + the graph's marginal covariance of p_ref (PoseGraph::translation_covariance, once
// per reference; capped by the fix's) + the fix's reported position covariance + the GPS and
// radar velocity covariances + the heading uncertainty of the world frame (from the reference
// fixes' geometry) acting on dp and v together: on consistent data lambda ~ chi2(6) (the unit
// test). ENU enters the world frame through the graph's current estimate of the alignment
// (refined by every fix: pose_graph.hpp). The chain and step tests between two raw fixes use
// dp_GPS of the two fixes.
//
// The fixes that gave the first alignment are tested against it once it exists: lambda = the
// 3-DoF chi-square of the fix's residual under the fit (reported sigmas); below the 99.9% quantile
// (16.27) the fix enters the graph at full weight (class normal), above it is left out (abnormal).
#include <cstddef>
#include <deque>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fusion/backend_config.hpp"
#include "fusion/gps_alignment.hpp"
#include "fusion/gps_gate.hpp"
#include "fusion/pose_graph.hpp"
#include "fusion/pose_graph_frames.hpp"
#include "sensors/measurements.hpp"

namespace afrlio::fusion {

// What the back end did with one GNSS epoch (timeline.csv: gps_lambda, gps_class, gps_weight).
struct GpsFixReport {
  double t = 0.0;
  double lambda = 0.0;  // NaN when not tested (no fix, alignment, first reference, policy off)
  GpsClass cls = GpsClass::kNone;
  double weight = 0.0;  // what multiplies the factor's squared residual (0: left out)
  bool in_graph = false;
  bool used_for_alignment = false;
  double rho = 0.0;  // smoothed weight after this fix (adaptive)
  bool probation = false;
};

struct KeyframeEstimate {
  double t = 0.0;
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();  // optimised
  Eigen::Isometry3d T_odom_body = Eigen::Isometry3d::Identity();   // as the odometry gave it
};

class Backend {
 public:
  explicit Backend(const BackendConfig& config);

  // One front-end frame. Returns true when it became a keyframe. Solves the graph when a
  // keyframe or a GPS factor was added (at most once per call). Throws std::invalid_argument on
  // non-finite or out-of-order samples.
  bool add_odometry(const OdometrySample& sample);

  // One GNSS epoch (fix == false: no fix, reported as class none). Fixes are processed once the
  // odometry covers their time. Throws std::invalid_argument on bad sigmas or out-of-order stamps.
  void add_gps(const sensors::GnssFix& fix);

  const Eigen::Isometry3d& T_world_odom() const { return T_world_odom_; }
  Eigen::Isometry3d fused(const Eigen::Isometry3d& T_odom_body) const {
    return T_world_odom_ * T_odom_body;
  }
  // ENU from the graph's world frame, once the alignment exists.
  std::optional<Eigen::Isometry3d> T_enu_world() const;
  const std::optional<GpsAlignment>& alignment() const { return aligner_.alignment(); }

  const std::vector<GpsFixReport>& gps_reports() const { return reports_; }
  std::vector<KeyframeEstimate> keyframes() const;
  // The keyframes after the whole graph was smoothed once more (PoseGraph::smoothed_poses): the
  // final trajectory, in which the fixes after an outage also correct the poses before them.
  std::vector<KeyframeEstimate> smoothed_keyframes(GraphSolveSummary* summary = nullptr) const;
  const GraphSolveSummary& last_solve() const { return last_solve_; }
  const BackendConfig& config() const { return config_; }

 private:
  // A GNSS epoch mapped into the world frame, with the odometry at its time.
  struct FixState {
    double t = 0.0;
    Eigen::Vector3d p_enu = Eigen::Vector3d::Zero();  // GPS antenna position
    Eigen::Vector3d v_enu = Eigen::Vector3d::Zero();  // GPS velocity
    double sigma_h = 1.0, sigma_v = 1.0, sigma_vel = 1.0;  // as the receiver reported them
    Eigen::Isometry3d T_odom_body = Eigen::Isometry3d::Identity();
    Eigen::Vector3d p_odom_antenna = Eigen::Vector3d::Zero();
    Eigen::Vector3d v_odom = Eigen::Vector3d::Zero();
    Eigen::Matrix3d Sigma_v_odom = Eigen::Matrix3d::Identity();
    std::uint64_t index = 0;  // odometry sample nearest in time
    // The graph's correction when this fix came: a reference maps the odometry increments after
    // it into the world frame with this rotation, not with later corrections that the fixes under
    // test have themselves pulled.
    Eigen::Matrix3d R_world_odom = Eigen::Matrix3d::Identity();
    double heading_var = 0.0;  // of the world frame when this fix became a reference
    // The newest keyframe at or before the fix and the antenna in its body frame.
    int keyframe = -1;
    Eigen::Vector3d p_keyframe_antenna = Eigen::Vector3d::Zero();
    bool raw_reference = false;  // tested against as the raw fix, not the graph's estimate
    // The graph's covariance of the reference keyframe's position, computed at its first test.
    mutable std::optional<Eigen::Matrix3d> Sigma_fused;
  };
  struct KeyframeInfo {
    double t = 0.0;
    Eigen::Isometry3d T_odom_body = Eigen::Isometry3d::Identity();
    int graph_index = 0;
  };

  void process_pending();
  void process_fix(const sensors::GnssFix& fix);
  // Once the first fixes gave the alignment: it enters the graph, and each fix it used is tested
  // against it and, if consistent, becomes a graph factor.
  void start_alignment(const GpsAlignment& a);
  // lambda of equation (6). fused_reference: the reference antenna from the graph's estimate
  // (the gate's test); otherwise from the raw reference fix (the chain test between fixes).
  double statistic(const FixState& ref, const FixState& cur, bool fused_reference) const;
  void push_heading(const Eigen::Vector3d& p_world);
  double heading_var() const;
  void attach_factor(const FixState& fix, double weight);
  void prune();

  BackendConfig config_;
  GpsGate gate_;
  GpsAlignmentEstimator aligner_;
  PoseGraph graph_;
  OdometryBuffer buffer_;

  std::vector<KeyframeInfo> keyframes_;
  Matrix6d Sigma_since_keyframe_ = Matrix6d::Zero();
  Eigen::Isometry3d T_world_odom_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_enu_ = Eigen::Isometry3d::Identity();
  bool dirty_ = false;
  GraphSolveSummary last_solve_;

  std::deque<sensors::GnssFix> pending_;
  // The fixes collected for the alignment (the estimator's pairs, newest last) and their reports.
  std::deque<std::pair<FixState, std::size_t>> alignment_fixes_;
  double t_last_fix_ = -1e300;
  std::optional<FixState> reference_;
  std::optional<FixState> previous_;
  std::optional<FixState> last_in_graph_;
  std::deque<Eigen::Vector3d> heading_positions_;
  double heading_path_m_ = 0.0;
  double sigma_h_last_ = 1.0;  // reported sigma_h of the newest fix
  std::vector<GpsFixReport> reports_;
};

}  // namespace afrlio::fusion
