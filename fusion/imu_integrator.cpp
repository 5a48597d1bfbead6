#include "fusion/imu_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "fusion/state.hpp"

namespace afrlio::fusion {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

void check_state(const ImuState& x) {
  if (!std::isfinite(x.t) || !x.R_world_body.allFinite() || !x.p_world_body.allFinite() ||
      !x.v_world.allFinite() || !x.b_g.allFinite() || !x.b_a.allFinite() || !x.g_world.allFinite()) {
    fail("ImuState at t = " + std::to_string(x.t) + " is not finite");
  }
}

// The pose at x with the input held over the next interval.
ImuPose pose_of(const ImuState& x, const sensors::ImuSample& s) {
  ImuPose p;
  p.t = x.t;
  p.R_world_body = x.R_world_body;
  p.p_world_body = x.p_world_body;
  p.v_world = x.v_world;
  p.w_body = s.gyro - x.b_g;
  p.f_body = s.accel - x.b_a;
  p.g_world = x.g_world;
  return p;
}

// The coefficients of Exp, G1 and G2 as polynomials in K = [phi]x:
//   Exp = I + c1 K + c2 K^2, G1 = I + c2 K + c3 K^2, G2 = I/2 + c3 K + c4 K^2,
// c1 = sin(t)/t, c2 = (1 - cos t)/t^2, c3 = (t - sin t)/t^3, c4 = (t^2/2 + cos t - 1)/t^4.
struct Coefficients {
  double c1, c2, c3, c4;
};

Coefficients coefficients(double theta2) {
  if (theta2 < 1e-2) {  // theta < 0.1: power series to theta^8, truncation below 1e-17
    const double x = theta2;
    auto series = [x](double a0, double a1, double a2, double a3, double a4) {
      return a0 + x * (a1 + x * (a2 + x * (a3 + x * a4)));
    };
    return {series(1.0, -1.0 / 6, 1.0 / 120, -1.0 / 5040, 1.0 / 362880),
            series(0.5, -1.0 / 24, 1.0 / 720, -1.0 / 40320, 1.0 / 3628800),
            series(1.0 / 6, -1.0 / 120, 1.0 / 5040, -1.0 / 362880, 1.0 / 39916800),
            series(1.0 / 24, -1.0 / 720, 1.0 / 40320, -1.0 / 3628800, 1.0 / 479001600)};
  }
  const double t = std::sqrt(theta2);
  const double s = std::sin(t), c = std::cos(t);
  return {s / t, (1.0 - c) / theta2, (t - s) / (theta2 * t), (0.5 * theta2 + c - 1.0) / (theta2 * theta2)};
}

}  // namespace

Eigen::Matrix3d so3_exp(const Eigen::Vector3d& phi) {
  const Coefficients k = coefficients(phi.squaredNorm());
  const Eigen::Matrix3d K = so3::hat(phi);
  return Eigen::Matrix3d::Identity() + k.c1 * K + k.c2 * K * K;
}

Eigen::Vector3d so3_exp_apply(const Eigen::Vector3d& phi, const Eigen::Vector3d& x) {
  const Coefficients k = coefficients(phi.squaredNorm());
  const Eigen::Vector3d c = phi.cross(x);
  return x + k.c1 * c + k.c2 * phi.cross(c);
}

Eigen::Vector3d gamma1_apply(const Eigen::Vector3d& phi, const Eigen::Vector3d& x) {
  const Coefficients k = coefficients(phi.squaredNorm());
  const Eigen::Vector3d c = phi.cross(x);
  return x + k.c2 * c + k.c3 * phi.cross(c);
}

Eigen::Vector3d gamma2_apply(const Eigen::Vector3d& phi, const Eigen::Vector3d& x) {
  const Coefficients k = coefficients(phi.squaredNorm());
  const Eigen::Vector3d c = phi.cross(x);
  return 0.5 * x + k.c3 * c + k.c4 * phi.cross(c);
}

Eigen::Vector3d exp_gamma2_apply(const Eigen::Vector3d& phi, const Eigen::Vector3d& x, double s,
                                 const Eigen::Vector3d& f) {
  const Coefficients k = coefficients(phi.squaredNorm());
  const Eigen::Vector3d cx = phi.cross(x);
  const Eigen::Vector3d cf = phi.cross(f);
  return x + k.c1 * cx + k.c2 * phi.cross(cx) + s * (0.5 * f + k.c3 * cf + k.c4 * phi.cross(cf));
}

ImuState propagate(const ImuState& x, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel,
                   double dt) {
  if (!(dt >= 0.0) || !std::isfinite(dt)) fail("propagate: dt = " + std::to_string(dt) + " must be >= 0");
  if (!gyro.allFinite() || !accel.allFinite()) fail("propagate: IMU input is not finite");
  ImuState y = x;
  const Eigen::Vector3d phi = (gyro - x.b_g) * dt;
  const Eigen::Vector3d f = accel - x.b_a;
  y.t = x.t + dt;
  y.R_world_body = x.R_world_body * so3_exp(phi);
  y.v_world = x.v_world + x.R_world_body * gamma1_apply(phi, f) * dt + x.g_world * dt;
  y.p_world_body = x.p_world_body + x.v_world * dt +
                   x.R_world_body * gamma2_apply(phi, f) * (dt * dt) + 0.5 * x.g_world * (dt * dt);
  return y;
}

ImuState propagate(const ImuState& x0, std::span<const sensors::ImuSample> samples, double t_end,
                   std::vector<ImuPose>* poses) {
  check_state(x0);
  if (samples.empty()) fail("propagate: no IMU samples to propagate with");
  if (!std::isfinite(t_end) || t_end < x0.t) {
    std::ostringstream os;
    os << "propagate: t_end = " << t_end << " is before the state time " << x0.t;
    fail(os.str());
  }
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (!std::isfinite(samples[k].t) || !samples[k].gyro.allFinite() || !samples[k].accel.allFinite())
      fail("propagate: IMU sample " + std::to_string(k) + " is not finite");
    if (k > 0 && samples[k].t < samples[k - 1].t)
      fail("propagate: IMU samples are not sorted at sample " + std::to_string(k));
  }
  // First sample whose interval (t_{k-1}, t_k] covers times just after x0.t.
  std::size_t k = static_cast<std::size_t>(
      std::upper_bound(samples.begin(), samples.end(), x0.t,
                       [](double t, const sensors::ImuSample& s) { return t < s.t; }) -
      samples.begin());
  ImuState x = x0;
  while (true) {
    const sensors::ImuSample& s = samples[std::min(k, samples.size() - 1)];
    const double t_next = k < samples.size() ? std::min(samples[k].t, t_end) : t_end;
    if (t_next > x.t) {
      if (poses) poses->push_back(pose_of(x, s));
      x = propagate(x, s.gyro, s.accel, t_next - x.t);
      x.t = t_next;  // exact stamps, no accumulated rounding
    }
    if (t_next >= t_end) {
      // The last pose carries the last input, for extrapolation past t_end.
      if (poses) poses->push_back(pose_of(x, s));
      return x;
    }
    ++k;
  }
}

PoseTrajectory::PoseTrajectory(std::vector<ImuPose> poses, double max_extrapolation)
    : poses_(std::move(poses)), max_extrapolation_(max_extrapolation) {
  if (poses_.empty()) fail("PoseTrajectory: no poses");
  if (!(max_extrapolation_ >= 0.0)) fail("PoseTrajectory: max_extrapolation must be >= 0");
  for (std::size_t k = 0; k < poses_.size(); ++k) {
    const ImuPose& p = poses_[k];
    if (!std::isfinite(p.t) || !p.R_world_body.allFinite() || !p.p_world_body.allFinite() ||
        !p.v_world.allFinite() || !p.w_body.allFinite() || !p.f_body.allFinite() ||
        !p.g_world.allFinite())
      fail("PoseTrajectory: pose " + std::to_string(k) + " is not finite");
    if (k > 0 && !(p.t > poses_[k - 1].t))
      fail("PoseTrajectory: pose times are not increasing at pose " + std::to_string(k));
  }
}

PoseTrajectory PoseTrajectory::from_imu(const ImuState& x, std::span<const sensors::ImuSample> samples,
                                        double t_end, double max_extrapolation) {
  std::vector<ImuPose> poses;
  propagate(x, samples, t_end, &poses);
  return PoseTrajectory(std::move(poses), max_extrapolation);
}

double PoseTrajectory::t_begin() const {
  if (poses_.empty()) fail("PoseTrajectory: empty");
  return poses_.front().t;
}

double PoseTrajectory::t_end() const {
  if (poses_.empty()) fail("PoseTrajectory: empty");
  return poses_.back().t;
}

std::size_t PoseTrajectory::interval(double t) const {
  if (poses_.empty()) fail("PoseTrajectory: empty");
  if (!(t >= poses_.front().t - max_extrapolation_ && t <= poses_.back().t + max_extrapolation_)) {
    std::ostringstream os;
    os << "PoseTrajectory: t = " << t << " is outside [" << poses_.front().t << ", "
       << poses_.back().t << "] by more than " << max_extrapolation_ << " s";
    fail(os.str());
  }
  const auto it = std::upper_bound(poses_.begin(), poses_.end(), t,
                                   [](double tt, const ImuPose& p) { return tt < p.t; });
  return it == poses_.begin() ? 0 : static_cast<std::size_t>(it - poses_.begin()) - 1;
}

Eigen::Isometry3d PoseTrajectory::T_world_body(double t) const {
  return T_world_body(t, interval(t));
}

Eigen::Isometry3d PoseTrajectory::T_world_body(double t, std::size_t k) const {
  if (k >= poses_.size()) fail("PoseTrajectory: interval " + std::to_string(k) + " does not exist");
  const ImuPose& p = poses_[k];
  const double tau = t - p.t;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d phi = p.w_body * tau;
  T.linear() = p.R_world_body * so3_exp(phi);
  T.translation() = p.p_world_body + p.v_world * tau +
                    p.R_world_body * gamma2_apply(phi, p.f_body) * (tau * tau) +
                    0.5 * p.g_world * (tau * tau);
  return T;
}

}  // namespace afrlio::fusion
