#include "fusion/pose_graph_frames.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "fusion/state.hpp"

namespace afrlio::fusion {
namespace {

// Ad(T) for the [dtheta; dp] order: T Exp(xi) T^-1 = Exp(Ad(T) xi).
Matrix6d adjoint(const Eigen::Isometry3d& T) {
  Matrix6d Ad = Matrix6d::Zero();
  const Eigen::Matrix3d R = T.linear();
  Ad.topLeftCorner<3, 3>() = R;
  Ad.bottomLeftCorner<3, 3>() = so3::hat(T.translation()) * R;
  Ad.bottomRightCorner<3, 3>() = R;
  return Ad;
}

Matrix6d symmetric(const Matrix6d& M) {
  return 0.5 * (M + M.transpose());
}

}  // namespace

bool set_sample_velocity(OdometrySample& sample, bool radar_valid,
                         const Eigen::Vector3d& v_radar_odom, const Eigen::Matrix3d& Sigma_radar_odom,
                         const Eigen::Vector3d& v_filter_odom, double filter_sigma) {
  constexpr double kChi2_3_999 = 16.27;
  const Eigen::Matrix3d Sigma_filter = Eigen::Matrix3d::Identity() * (filter_sigma * filter_sigma);
  if (radar_valid && v_radar_odom.allFinite() && Sigma_radar_odom.allFinite()) {
    const Eigen::Vector3d d = v_radar_odom - v_filter_odom;
    const Eigen::Matrix3d S = 0.5 * (Sigma_radar_odom + Sigma_radar_odom.transpose()) + Sigma_filter;
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(S);
    if (ldlt.info() == Eigen::Success && d.dot(ldlt.solve(d)) <= kChi2_3_999) {
      sample.v_odom_body = v_radar_odom;
      sample.Sigma_v_odom = Sigma_radar_odom;
      return true;
    }
  }
  sample.v_odom_body = v_filter_odom;
  sample.Sigma_v_odom = Sigma_filter;
  return false;
}

Matrix6d increment_covariance_from_absolute(const Matrix6d& Sigma_prev, const Matrix6d& Sigma_cur,
                                            double floor) {
  if (!Sigma_prev.allFinite() || !Sigma_cur.allFinite() || !(floor > 0.0)) {
    throw std::invalid_argument(
        "increment_covariance_from_absolute: covariances must be finite and the floor > 0.");
  }
  const Eigen::SelfAdjointEigenSolver<Matrix6d> es(symmetric(Sigma_cur - Sigma_prev));
  const Eigen::Matrix<double, 6, 1> ev = es.eigenvalues().cwiseMax(floor);
  return symmetric(es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose());
}

Matrix6d compose_increment_covariance(const Matrix6d& Sigma_ab, const Eigen::Isometry3d& T_bc,
                                      const Matrix6d& Sigma_bc) {
  const Matrix6d Ad = adjoint(T_bc.inverse());
  return symmetric(Ad * Sigma_ab * Ad.transpose() + Sigma_bc);
}

void OdometryBuffer::push(const OdometrySample& s) {
  if (!std::isfinite(s.t) || !s.T_odom_body.matrix().allFinite() ||
      !s.Sigma_increment.allFinite() || !s.v_odom_body.allFinite() || !s.Sigma_v_odom.allFinite()) {
    throw std::invalid_argument("OdometrySample at t = " + std::to_string(s.t) +
                                " has a non-finite field.");
  }
  if (!samples_.empty() && !(s.t > samples_.back().t)) {
    throw std::invalid_argument(
        "OdometrySample at t = " + std::to_string(s.t) +
        " is not after the previous one (t = " + std::to_string(samples_.back().t) + ").");
  }
  samples_.push_back(s);
  while (static_cast<int>(samples_.size()) > capacity_) {
    samples_.pop_front();
    ++base_;
  }
}

bool OdometryBuffer::interpolate(double t, OdometryAt& out) const {
  if (samples_.empty() || t < samples_.front().t || t > samples_.back().t) return false;
  // First sample with time >= t.
  const auto it = std::lower_bound(samples_.begin(), samples_.end(), t,
                                   [](const OdometrySample& s, double tt) { return s.t < tt; });
  const std::size_t j = static_cast<std::size_t>(it - samples_.begin());
  if (j == 0 || it->t == t) {
    out.T_odom_body = it->T_odom_body;
    out.v_odom_body = it->v_odom_body;
    out.Sigma_v_odom = it->Sigma_v_odom;
    out.index = base_ + j;
    return true;
  }
  const OdometrySample& a = samples_[j - 1];
  const OdometrySample& b = samples_[j];
  const double s = (t - a.t) / (b.t - a.t);
  const Eigen::Quaterniond qa(a.T_odom_body.linear());
  const Eigen::Quaterniond qb(b.T_odom_body.linear());
  out.T_odom_body = Eigen::Isometry3d::Identity();
  out.T_odom_body.linear() = qa.slerp(s, qb).normalized().toRotationMatrix();
  out.T_odom_body.translation() =
      (1.0 - s) * a.T_odom_body.translation() + s * b.T_odom_body.translation();
  out.v_odom_body = (1.0 - s) * a.v_odom_body + s * b.v_odom_body;
  const OdometrySample& nearest = s < 0.5 ? a : b;
  out.Sigma_v_odom = nearest.Sigma_v_odom;
  out.index = base_ + (s < 0.5 ? j - 1 : j);
  return true;
}

Matrix6d OdometryBuffer::drift_covariance(std::uint64_t from, std::uint64_t to) const {
  if (!contains(from) || !contains(to) || from > to) {
    throw std::invalid_argument("OdometryBuffer::drift_covariance: samples " +
                                std::to_string(from) + ".." + std::to_string(to) +
                                " are not in the buffer.");
  }
  Matrix6d P = Matrix6d::Zero();
  Matrix6d F = Matrix6d::Identity();
  Matrix6d G = Matrix6d::Zero();
  for (std::uint64_t j = from + 1; j <= to; ++j) {
    const OdometrySample& prev = at(j - 1);
    const OdometrySample& cur = at(j);
    const Eigen::Vector3d dp = cur.T_odom_body.translation() - prev.T_odom_body.translation();
    F.bottomLeftCorner<3, 3>() = -so3::hat(dp);
    const Eigen::Matrix3d R = cur.T_odom_body.linear();
    G.topLeftCorner<3, 3>() = R;
    G.bottomRightCorner<3, 3>() = R;
    P = F * P * F.transpose() + G * cur.Sigma_increment * G.transpose();
  }
  return symmetric(P);
}

void OdometryBuffer::drop_before(std::uint64_t keep_from) {
  while (!samples_.empty() && base_ < keep_from && samples_.size() > 1) {
    samples_.pop_front();
    ++base_;
  }
}

}  // namespace afrlio::fusion
