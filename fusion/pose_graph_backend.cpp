#include "fusion/pose_graph_backend.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace afrlio::fusion {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A weight this small moves nothing: the fix is reported with it but left out of the graph.
constexpr double kMinFactorWeight = 1e-3;

Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d W;
  W << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return W;
}

void check_fix(const sensors::GnssFix& f) {
  const std::string at = "GnssFix at t = " + std::to_string(f.t);
  if (!std::isfinite(f.t)) throw std::invalid_argument("GnssFix has a non-finite time.");
  if (!f.fix) return;
  if (!f.p_enu.allFinite() || !f.v_enu.allFinite()) {
    throw std::invalid_argument(at + " has a non-finite position or velocity.");
  }
  if (!(f.sigma_h > 0.0) || !(f.sigma_v > 0.0) || !(f.sigma_vel > 0.0) ||
      !std::isfinite(f.sigma_h + f.sigma_v + f.sigma_vel)) {
    throw std::invalid_argument(at + " reports a sigma that is not finite and > 0 (sigma_h " +
                                std::to_string(f.sigma_h) + ", sigma_v " +
                                std::to_string(f.sigma_v) + ", sigma_vel " +
                                std::to_string(f.sigma_vel) + ").");
  }
}

}  // namespace

Backend::Backend(const BackendConfig& config)
    : config_(config),
      gate_(config.policy, config.gate),
      aligner_(config.alignment),
      graph_(config.graph),
      buffer_(config.max_buffered_frames) {
  validate(config);
}

std::optional<Eigen::Isometry3d> Backend::T_enu_world() const {
  if (!aligner_.alignment()) return std::nullopt;
  return T_world_enu_.inverse();
}

std::vector<KeyframeEstimate> Backend::keyframes() const {
  std::vector<KeyframeEstimate> out;
  out.reserve(keyframes_.size());
  for (const KeyframeInfo& k : keyframes_) {
    out.push_back({k.t, graph_.pose(k.graph_index), k.T_odom_body});
  }
  return out;
}

std::vector<KeyframeEstimate> Backend::smoothed_keyframes(GraphSolveSummary* summary) const {
  const std::vector<Eigen::Isometry3d> poses = graph_.smoothed_poses(summary);
  std::vector<KeyframeEstimate> out;
  out.reserve(keyframes_.size());
  for (const KeyframeInfo& k : keyframes_) {
    out.push_back({k.t, poses[static_cast<std::size_t>(k.graph_index)], k.T_odom_body});
  }
  return out;
}

bool Backend::add_odometry(const OdometrySample& sample) {
  const bool first = buffer_.empty();
  const Eigen::Isometry3d T_prev =
      first ? sample.T_odom_body : buffer_.at(buffer_.last_index()).T_odom_body;
  buffer_.push(sample);
  bool is_keyframe = false;
  if (first) {
    graph_.add_first_keyframe(sample.T_odom_body);
    keyframes_.push_back({sample.t, sample.T_odom_body, 0});
    T_world_odom_ = Eigen::Isometry3d::Identity();
    is_keyframe = true;
  } else {
    Sigma_since_keyframe_ = compose_increment_covariance(
        Sigma_since_keyframe_, T_prev.inverse() * sample.T_odom_body, sample.Sigma_increment);
    const KeyframeInfo& last = keyframes_.back();
    const Eigen::Isometry3d T_kf_cur = last.T_odom_body.inverse() * sample.T_odom_body;
    const double angle = Eigen::AngleAxisd(T_kf_cur.linear()).angle();
    const KeyframeConfig& kc = config_.keyframes;
    if (T_kf_cur.translation().norm() >= kc.min_distance_m || angle >= kc.min_angle_rad ||
        sample.t - last.t >= kc.max_interval_s) {
      const int k =
          graph_.add_keyframe(T_world_odom_ * sample.T_odom_body, T_kf_cur, Sigma_since_keyframe_);
      keyframes_.push_back({sample.t, sample.T_odom_body, k});
      Sigma_since_keyframe_.setZero();
      is_keyframe = true;
      dirty_ = true;
    }
  }
  process_pending();
  if (dirty_) {
    last_solve_ = graph_.optimize();
    if (graph_.has_alignment()) T_world_enu_ = graph_.T_enu_world().inverse();
    const KeyframeInfo& newest = keyframes_.back();
    T_world_odom_ = graph_.pose(newest.graph_index) * newest.T_odom_body.inverse();
    dirty_ = false;
  }
  prune();
  return is_keyframe;
}

void Backend::add_gps(const sensors::GnssFix& fix) {
  check_fix(fix);
  if (fix.t < t_last_fix_) {
    throw std::invalid_argument(
        "GnssFix at t = " + std::to_string(fix.t) +
        " is older than the previous fix (t = " + std::to_string(t_last_fix_) + ").");
  }
  t_last_fix_ = fix.t;
  pending_.push_back(fix);
  process_pending();
}

void Backend::process_pending() {
  while (!pending_.empty() && !buffer_.empty() && pending_.front().t <= buffer_.t_last()) {
    const sensors::GnssFix fix = pending_.front();
    pending_.pop_front();
    process_fix(fix);
  }
}

void Backend::process_fix(const sensors::GnssFix& fix) {
  GpsFixReport report;
  report.t = fix.t;
  report.lambda = kNaN;
  OdometryAt odo;
  if (!fix.fix || config_.policy == GpsPolicy::kOff || !buffer_.interpolate(fix.t, odo)) {
    reports_.push_back(report);  // no fix, GPS off, or older than the buffered odometry
    return;
  }
  sigma_h_last_ = fix.sigma_h;
  FixState cur;
  cur.t = fix.t;
  cur.T_odom_body = odo.T_odom_body;
  cur.p_odom_antenna = odo.T_odom_body * config_.p_body_antenna;
  cur.v_odom = odo.v_odom_body;
  cur.Sigma_v_odom = odo.Sigma_v_odom;
  cur.index = odo.index;
  cur.R_world_odom = T_world_odom_.linear();

  cur.p_enu = fix.p_enu;
  cur.v_enu = fix.v_enu;
  cur.sigma_h = fix.sigma_h;
  cur.sigma_v = fix.sigma_v;
  cur.sigma_vel = fix.sigma_vel;
  {
    // The newest keyframe at or before the fix carries its antenna (its factor and reference).
    auto it = std::upper_bound(keyframes_.begin(), keyframes_.end(), fix.t,
                               [](double t, const KeyframeInfo& k) { return t < k.t; });
    if (it == keyframes_.begin()) ++it;
    cur.keyframe = (it - 1)->graph_index;
    cur.p_keyframe_antenna = (it - 1)->T_odom_body.inverse() * cur.p_odom_antenna;
  }

  if (!aligner_.alignment()) {
    report.used_for_alignment = true;
    reports_.push_back(report);
    alignment_fixes_.emplace_back(cur, reports_.size() - 1);
    const Eigen::Vector3d p_world_antenna = T_world_odom_ * cur.p_odom_antenna;
    if (auto a = aligner_.add(p_world_antenna, fix.p_enu, fix.sigma_h)) {
      start_alignment(*a);
      // The fix that completed the alignment is the first reference.
      cur.heading_var = heading_var();
      reference_ = cur;
      previous_ = cur;
    }
    return;
  }
  cur.heading_var = heading_var();

  GateInput in;
  in.t = fix.t;
  in.lambda = reference_ && buffer_.contains(reference_->index)
                  ? statistic(*reference_, cur, true)
                  : kNaN;
  in.lambda_chain =
      previous_ && buffer_.contains(previous_->index) ? statistic(*previous_, cur, false) : kNaN;
  // The step test's baseline: the last fix the graph took if it is recent, else the previous one
  // (after an outage nothing recent is in the graph).
  const bool recent = last_in_graph_ && buffer_.contains(last_in_graph_->index) &&
                      cur.t - last_in_graph_->t <= config_.gate.outage_gap_s;
  in.lambda_step = recent ? statistic(*last_in_graph_, cur, false) : in.lambda_chain;
  const GateDecision d = gate_.decide(in);
  report.lambda = in.lambda;
  report.cls = d.cls;
  report.weight = d.weight;
  report.rho = d.rho;
  report.probation = d.probation;
  if (d.weight >= kMinFactorWeight) {
    attach_factor(cur, d.weight);
    report.in_graph = true;
    last_in_graph_ = cur;
  }
  if (d.becomes_reference) {
    push_heading(cur.p_enu);
    cur.heading_var = heading_var();
    // A reference from the gate's recovery (on probation) has not pulled the graph: the fixes after
    // it are tested against the fix itself until a trusted one takes over.
    cur.raw_reference = d.probation;
    reference_ = cur;
  }
  previous_ = cur;
  reports_.push_back(report);
}

double Backend::statistic(const FixState& ref, const FixState& cur, bool fused_reference) const {
  Eigen::Matrix3d R_wo = ref.R_world_odom;
  const Eigen::Matrix3d R_we = T_world_enu_.linear();
  Vector6d e;
  if (fused_reference && !ref.raw_reference && ref.keyframe >= 0) {
    // Equation (5) from the graph's estimate of the reference antenna (the fixes around it
    // averaged, the reference fix's own error mostly gone), carried by the odometry increment
    // with the correction the graph now gives the reference keyframe.
    const Eigen::Isometry3d T_world_kf = graph_.pose(ref.keyframe);
    R_wo = T_world_kf.linear() *
           keyframes_[static_cast<std::size_t>(ref.keyframe)].T_odom_body.linear().transpose();
    const Eigen::Vector3d p_pred =
        T_world_kf * ref.p_keyframe_antenna + R_wo * (cur.p_odom_antenna - ref.p_odom_antenna);
    e.head<3>() = p_pred - T_world_enu_ * cur.p_enu;
  } else {
    // Between two raw fixes (the chain test): dp_RLIO - dp_GPS.
    e.head<3>() = R_wo * (cur.p_odom_antenna - ref.p_odom_antenna) - R_we * (cur.p_enu - ref.p_enu);
  }
  const Eigen::Vector3d dp_rlio = R_wo * (cur.p_odom_antenna - ref.p_odom_antenna);
  const Eigen::Vector3d v_rlio = R_wo * cur.v_odom;
  e.tail<3>() = v_rlio - R_we * cur.v_enu;

  // Odometry drift from the reference to this fix, x = [dtheta_w; dp_w] in the odom frame, mapped
  // to e: antenna position error dp_w - [R l]_x dtheta_w, velocity error -[v]_x dtheta_w.
  Matrix6d A = Matrix6d::Zero();
  if (ref.index < cur.index) {
    const Matrix6d P = buffer_.drift_covariance(ref.index, cur.index);
    Matrix6d M = Matrix6d::Zero();
    M.topLeftCorner<3, 3>() = -hat(cur.T_odom_body.linear() * config_.p_body_antenna);
    M.topRightCorner<3, 3>() = Eigen::Matrix3d::Identity();
    M.bottomLeftCorner<3, 3>() = -hat(cur.v_odom);
    Matrix6d Rw = Matrix6d::Zero();
    Rw.topLeftCorner<3, 3>() = R_wo;
    Rw.bottomRightCorner<3, 3>() = R_wo;
    A = Rw * M * P * M.transpose() * Rw.transpose();
  }
  // Reported position covariances, diagonal in ENU with equal east and north: rotating them about
  // the vertical into the world frame changes nothing.
  auto Sigma_p = [](const FixState& f) {
    return Eigen::Vector3d(f.sigma_h * f.sigma_h, f.sigma_h * f.sigma_h, f.sigma_v * f.sigma_v)
        .asDiagonal()
        .toDenseMatrix();
  };
  // The reference's own term: the raw fix's covariance, or for the graph's estimate its marginal
  // covariance (PoseGraph::translation_covariance, once per reference).
  Eigen::Matrix3d Sigma_ref = Sigma_p(ref);
  if (fused_reference && !ref.raw_reference && ref.keyframe >= 0) {
    if (!ref.Sigma_fused) {
      const auto C = graph_.translation_covariance(ref.keyframe);
      ref.Sigma_fused = C ? Eigen::Matrix3d(0.5 * (*C + C->transpose())) : Sigma_ref;
    }
    // The graph's covariance unless the fix's is the smaller on every axis.
    if ((ref.Sigma_fused->diagonal().array() < Sigma_ref.diagonal().array()).any()) {
      Sigma_ref = *ref.Sigma_fused;
    }
  }
  A.topLeftCorner<3, 3>() += Sigma_ref + Sigma_p(cur);
  A.bottomRightCorner<3, 3>() += Eigen::Matrix3d::Identity() * (cur.sigma_vel * cur.sigma_vel) +
                                 R_wo * cur.Sigma_v_odom * R_wo.transpose();
  // Heading of the world frame: a yaw error psi rotates dp and v alike: e += psi [z x dp; z x v].
  Vector6d J;
  J.head<3>() = Eigen::Vector3d::UnitZ().cross(dp_rlio);
  J.tail<3>() = Eigen::Vector3d::UnitZ().cross(v_rlio);
  A += ref.heading_var * J * J.transpose();
  A = 0.5 * (A + A.transpose()).eval();
  return chi_square_statistic(e, A);  // equation (6)
}

void Backend::push_heading(const Eigen::Vector3d& p_world) {
  if (!heading_positions_.empty()) {
    heading_path_m_ += (p_world - heading_positions_.back()).head<2>().norm();
  }
  heading_positions_.push_back(p_world);
  while (heading_positions_.size() > 2 && heading_path_m_ > config_.gate.heading_window_m) {
    heading_path_m_ -= (heading_positions_[1] - heading_positions_[0]).head<2>().norm();
    heading_positions_.pop_front();
  }
}

double Backend::heading_var() const {
  const double floor = config_.gate.heading_sigma_floor_rad * config_.gate.heading_sigma_floor_rad;
  const std::vector<Eigen::Vector3d> p(heading_positions_.begin(), heading_positions_.end());
  return std::max(floor, heading_variance(p, sigma_h_last_));
}

void Backend::start_alignment(const GpsAlignment& a) {
  graph_.set_alignment(a.T_enu_world);
  T_world_enu_ = a.T_enu_world.inverse();
  // The estimator keeps its newest pairs (it drops the oldest half on a bad fit): ours likewise.
  while (alignment_fixes_.size() > aligner_.world_positions().size()) alignment_fixes_.pop_front();
  // The alignment fixes pin the heading first.
  for (const auto& [f, index] : alignment_fixes_) push_heading(f.p_enu);
  // 3-DoF chi-square quantile 99.9% (../shared/notes/anchors.md lists the 6-DoF ones).
  constexpr double kChi2_3_999 = 16.27;
  for (const auto& [f, index] : alignment_fixes_) {
    const Eigen::Vector3d r = a.T_enu_world * (T_world_odom_ * f.p_odom_antenna) - f.p_enu;
    const double lambda = r.head<2>().squaredNorm() / (f.sigma_h * f.sigma_h) +
                          r.z() * r.z() / (f.sigma_v * f.sigma_v);
    GpsFixReport& report = reports_[index];
    report.lambda = lambda;
    const bool consistent = lambda <= kChi2_3_999;
    report.cls = consistent ? GpsClass::kNormal : GpsClass::kAbnormal;
    report.weight = consistent ? 1.0 : 0.0;
    report.rho = report.weight;
    if (consistent) {
      attach_factor(f, 1.0);
      report.in_graph = true;
      last_in_graph_ = f;
    }
  }
  alignment_fixes_.clear();
}

void Backend::attach_factor(const FixState& fix, double weight) {
  graph_.add_gps_factor(fix.keyframe, fix.p_keyframe_antenna, fix.p_enu, fix.sigma_h, fix.sigma_v,
                        weight, fix.t);
  dirty_ = true;
}

void Backend::prune() {
  if (buffer_.empty()) return;
  std::uint64_t keep = buffer_.last_index();
  if (reference_) keep = std::min(keep, reference_->index);
  if (previous_) keep = std::min(keep, previous_->index);
  if (last_in_graph_) keep = std::min(keep, last_in_graph_->index);
  // Late fixes: keep about 2 s of odometry behind the newest sample.
  while (keep > buffer_.first_index() && buffer_.t_last() - buffer_.at(keep).t < 2.0) --keep;
  buffer_.drop_before(keep);
}

}  // namespace afrlio::fusion
