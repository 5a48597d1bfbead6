#pragma once
// The odometry as the back end sees it: one sample per front-end frame, buffered for GPS
// association (interpolation at the fix time) and for the covariance of the odometry increment
// over any interval (the dp test across a gap, equation 5).
//
// Covariance conventions, shared with the pose graph:
// - An increment T_prev_cur has covariance Sigma (6x6, order [dtheta; dp]) of a right
//   perturbation: R_true = R Exp(dtheta), t_true = t + R dp.
// - The drift since a reference frame r is x = [dtheta_w; dp_w] in the odometry world frame:
//   R_true = Exp(dtheta_w) R, p_true = p + dp_w, with x = 0 at r. One step j-1 -> j with
//   increment noise n = [dtheta_s; dp_s] gives
//     dtheta_w,j = dtheta_w,j-1 + R_j dtheta_s
//     dp_w,j     = dp_w,j-1 - [p_j - p_j-1]_x dtheta_w,j-1 + R_j dp_s,
//   so Sigma_x <- F Sigma_x F^T + G Sigma G^T with F = [I 0; -[dp]_x I], G = diag(R_j, R_j).
#include <cstdint>
#include <deque>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace afrlio::fusion {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// What the odometry hands the back end at every frame.
struct OdometrySample {
  double t = 0.0;
  Eigen::Isometry3d T_odom_body = Eigen::Isometry3d::Identity();
  // Covariance of the increment from the previous sample (ignored for the first sample).
  Matrix6d Sigma_increment = Matrix6d::Identity() * 1e-6;
  // Body velocity from the radar ego velocity, rotated into the odometry world frame with the
  // filter's attitude, and the covariance of the measurement alone (R Sigma_body R^T): the back
  // end adds the attitude drift itself.
  Eigen::Vector3d v_odom_body = Eigen::Vector3d::Zero();
  Eigen::Matrix3d Sigma_v_odom = Eigen::Matrix3d::Identity() * 0.01;
};

// The velocity of equation (5), v_radar: the radar's ego velocity in the odometry world frame when
// it agrees with the filter's velocity (chi-square 3 DoF below its 99.9% quantile, 16.27, on
// Sigma_radar + filter_sigma^2 I), else the filter's velocity with covariance filter_sigma^2 I.
// The filter gates the ego velocity itself only in radar mode; a consensus that locked onto the
// wrong points (tens of m/s off past the last structure in view) must not reach the GPS test.
// Returns whether the radar velocity was used. Pass radar_valid = false without an ego velocity.
bool set_sample_velocity(OdometrySample& sample, bool radar_valid,
                         const Eigen::Vector3d& v_radar_odom, const Eigen::Matrix3d& Sigma_radar_odom,
                         const Eigen::Vector3d& v_filter_odom, double filter_sigma = 0.1);

// Increment covariance from two absolute pose covariances of the filter (same order, right
// perturbation): Sigma_cur - Sigma_prev, made symmetric positive definite with a floor on the
// eigenvalues. An approximation for filters that report only the absolute covariance.
Matrix6d increment_covariance_from_absolute(const Matrix6d& Sigma_prev, const Matrix6d& Sigma_cur,
                                            double floor = 1e-8);

// Sigma of T_ac = T_ab T_bc from Sigma_ab and Sigma_bc (independent, right perturbations):
//   Sigma_ac = Ad(T_bc^-1) Sigma_ab Ad(T_bc^-1)^T + Sigma_bc, with Ad for the [dtheta; dp] order.
Matrix6d compose_increment_covariance(const Matrix6d& Sigma_ab, const Eigen::Isometry3d& T_bc,
                                      const Matrix6d& Sigma_bc);

// The odometry pose and velocity at a time between two samples.
struct OdometryAt {
  Eigen::Isometry3d T_odom_body = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_odom_body = Eigen::Vector3d::Zero();
  Eigen::Matrix3d Sigma_v_odom = Eigen::Matrix3d::Identity();
  std::uint64_t index = 0;  // the sample nearest in time (absolute index)
};

class OdometryBuffer {
 public:
  explicit OdometryBuffer(int capacity) : capacity_(capacity) {}

  // Samples must come in strictly increasing time. Throws std::invalid_argument on a non-finite
  // or out-of-order sample. The oldest sample is dropped beyond the capacity.
  void push(const OdometrySample& sample);

  bool empty() const { return samples_.empty(); }
  double t_first() const { return samples_.front().t; }
  double t_last() const { return samples_.back().t; }
  std::uint64_t first_index() const { return base_; }
  std::uint64_t last_index() const { return base_ + samples_.size() - 1; }
  bool contains(std::uint64_t index) const { return index >= base_ && index <= last_index(); }
  const OdometrySample& at(std::uint64_t index) const { return samples_[index - base_]; }

  // Pose (slerp / lerp) and velocity (lerp) at t in [t_first, t_last]; false outside.
  bool interpolate(double t, OdometryAt& out) const;

  // Covariance of the drift x = [dtheta_w; dp_w] of sample `to` relative to sample `from`
  // (see the top of the file). Both must be in the buffer, from <= to.
  Matrix6d drift_covariance(std::uint64_t from, std::uint64_t to) const;

  // Drops samples older than index `keep_from`.
  void drop_before(std::uint64_t keep_from);

 private:
  int capacity_;
  std::deque<OdometrySample> samples_;
  std::uint64_t base_ = 0;
};

}  // namespace afrlio::fusion
