#pragma once
// Nominal IMU state propagation (paper III-C: x = [R p v b_g b_a g], forward propagation), used
// for LiDAR deskew and radar-to-LiDAR time alignment (III-B).
// Frames: world (gravity g_world, estimated), body = IMU frame. Discretisation: the bias-corrected
// rate w = gyro - b_g and specific force f = accel - b_a held constant in the body frame over each
// interval dt, integrated exactly (the same model as fusion/imu_propagation.hpp, the IESKF's):
//   R+ = R Exp(w dt),  v+ = v + R G1(w dt) f dt + g dt,  p+ = p + v dt + R G2(w dt) f dt^2 + g dt^2/2
// with G1(phi) = sum_n phi^n/(n+1)!, G2(phi) = sum_n phi^n/(n+2)! (powers of [phi]x).
// Sample k of a sensors::ImuSample stream is the average over (t_{k-1}, t_k], so the interval
// (t_{k-1}, t_k] is propagated with sample k (the first sample also covers anything before it, the
// last anything after it).
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sensors/measurements.hpp"

namespace afrlio::fusion {

struct ImuState {
  double t = 0.0;
  Eigen::Matrix3d R_world_body = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_world_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();  // gyro bias, rad/s
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();  // accelerometer bias, m/s^2
  Eigen::Vector3d g_world = Eigen::Vector3d(0.0, 0.0, -9.81);
};

// A pose on a propagated trajectory and the input held from it to the next pose.
struct ImuPose {
  double t = 0.0;
  Eigen::Matrix3d R_world_body = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_world_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_body = Eigen::Vector3d::Zero();   // bias-corrected angular rate
  Eigen::Vector3d f_body = Eigen::Vector3d::Zero();   // bias-corrected specific force
  Eigen::Vector3d g_world = Eigen::Vector3d(0.0, 0.0, -9.81);
};

// SO(3) exponential (Rodrigues), exact for any angle.
Eigen::Matrix3d so3_exp(const Eigen::Vector3d& phi);
// Exp(phi) * x, G1(phi) * x and G2(phi) * x without forming the matrices.
Eigen::Vector3d so3_exp_apply(const Eigen::Vector3d& phi, const Eigen::Vector3d& x);
Eigen::Vector3d gamma1_apply(const Eigen::Vector3d& phi, const Eigen::Vector3d& x);
Eigen::Vector3d gamma2_apply(const Eigen::Vector3d& phi, const Eigen::Vector3d& x);
// Exp(phi) x + s G2(phi) f with one evaluation of the coefficients (the per-point deskew kernel).
Eigen::Vector3d exp_gamma2_apply(const Eigen::Vector3d& phi, const Eigen::Vector3d& x, double s,
                                 const Eigen::Vector3d& f);

// One step with gyro and accel (raw, biases removed inside) held over dt >= 0.
ImuState propagate(const ImuState& x, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel,
                   double dt);

// From x.t to t_end >= x.t through samples (sorted by t, at least one). When poses is given, the
// timed poses are appended: the first at x.t, one at every sample stamp inside (x.t, t_end), the
// last at t_end. Throws std::invalid_argument on unsorted, non-finite or missing samples.
ImuState propagate(const ImuState& x, std::span<const sensors::ImuSample> samples, double t_end,
                   std::vector<ImuPose>* poses = nullptr);

// Body poses at any time, exact with respect to the propagation: inside the interval starting at
// pose k, T(t) = [R_k Exp(w_k tau), p_k + v_k tau + R_k G2(w_k tau) f_k tau^2 + g tau^2 / 2],
// tau = t - t_k. Up to
// max_extrapolation seconds outside [t_begin, t_end] the end intervals' inputs are extended.
class PoseTrajectory {
 public:
  PoseTrajectory() = default;
  explicit PoseTrajectory(std::vector<ImuPose> poses, double max_extrapolation = 0.1);
  static PoseTrajectory from_imu(const ImuState& x, std::span<const sensors::ImuSample> samples,
                                 double t_end, double max_extrapolation = 0.1);

  bool empty() const { return poses_.empty(); }
  double t_begin() const;
  double t_end() const;
  const std::vector<ImuPose>& poses() const { return poses_; }

  // Index of the pose whose interval holds t (binary search; throws outside the allowed range).
  std::size_t interval(double t) const;
  Eigen::Isometry3d T_world_body(double t) const;
  Eigen::Isometry3d T_world_body(double t, std::size_t interval) const;
  Eigen::Isometry3d operator()(double t) const { return T_world_body(t); }

 private:
  std::vector<ImuPose> poses_;
  double max_extrapolation_ = 0.1;
};

}  // namespace afrlio::fusion
