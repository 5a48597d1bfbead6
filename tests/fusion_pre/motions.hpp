#pragma once
// Smooth test motions with exact derivatives, and the IMU samples they produce (each the average
// over its interval, by Gauss-Legendre quadrature), for the propagation and deskew tests.
#include <cmath>
#include <functional>
#include <vector>

#include <Eigen/Geometry>

#include "fusion/imu_integrator.hpp"
#include "sensors/measurements.hpp"

namespace afrlio::test {

inline const Eigen::Vector3d kG(0.0, 0.0, -9.81);

// A smooth test motion with exact derivatives: position, orientation, velocity, acceleration,
// body rate. Samples are averages over their interval (by Gauss-Legendre quadrature).
struct Motion {
  std::function<Eigen::Vector3d(double)> p, v, a;
  std::function<Eigen::Matrix3d(double)> R;
  std::function<Eigen::Vector3d(double)> w;  // body rate
};

// Circle of radius r at speed s, heading along the tangent: constant body rate and body
// specific force, so the propagation must be exact.
inline Motion circle(double r, double s, double z = 0.0) {
  const double om = s / r;
  Motion m;
  m.p = [=](double t) { return Eigen::Vector3d(r * std::sin(om * t), r - r * std::cos(om * t), z); };
  m.v = [=](double t) { return Eigen::Vector3d(s * std::cos(om * t), s * std::sin(om * t), 0.0); };
  m.a = [=](double t) { return Eigen::Vector3d(-s * om * std::sin(om * t), s * om * std::cos(om * t), 0.0); };
  m.R = [=](double t) { return Eigen::AngleAxisd(om * t, Eigen::Vector3d::UnitZ()).toRotationMatrix(); };
  m.w = [=](double) { return Eigen::Vector3d(0.0, 0.0, om); };
  return m;
}

// A general motion: varying speed, yaw, roll and pitch oscillations.
inline Motion wobble() {
  Motion m;
  m.p = [](double t) { return Eigen::Vector3d(2.0 * t + 0.3 * std::sin(t), 0.5 * std::sin(0.7 * t), 0.1 * std::sin(2 * t)); };
  m.v = [](double t) { return Eigen::Vector3d(2.0 + 0.3 * std::cos(t), 0.35 * std::cos(0.7 * t), 0.2 * std::cos(2 * t)); };
  m.a = [](double t) { return Eigen::Vector3d(-0.3 * std::sin(t), -0.245 * std::sin(0.7 * t), -0.4 * std::sin(2 * t)); };
  // R = Rz(yaw) Ry(pitch) Rx(roll) with small oscillations; body rate from R^T dR/dt.
  auto R = [](double t) -> Eigen::Matrix3d {
    return Eigen::Matrix3d(Eigen::AngleAxisd(0.4 * std::sin(0.5 * t), Eigen::Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(0.05 * std::sin(3 * t), Eigen::Vector3d::UnitY()) *
                           Eigen::AngleAxisd(0.08 * std::sin(2.5 * t), Eigen::Vector3d::UnitX()));
  };
  m.R = R;
  m.w = [R](double t) -> Eigen::Vector3d {
    const double h = 1e-5;
    const Eigen::Matrix3d dR = (R(t + h) - R(t - h)) / (2 * h);
    const Eigen::Matrix3d W = R(t).transpose() * dR;
    return Eigen::Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) * 0.5;
  };
  return m;
}

inline std::vector<sensors::ImuSample> imu_samples(const Motion& m, double t0, double t1, double rate,
                                            const Eigen::Vector3d& b_g = Eigen::Vector3d::Zero(),
                                            const Eigen::Vector3d& b_a = Eigen::Vector3d::Zero()) {
  std::vector<sensors::ImuSample> out;
  const double dt = 1.0 / rate;
  const double gx[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, gw[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  for (double t = t0 + dt; t <= t1 + dt + 1e-12; t += dt) {
    sensors::ImuSample s;
    s.t = t;
    for (int q = 0; q < 3; ++q) {
      const double tq = t - dt / 2 + gx[q] * dt / 2;
      s.gyro += gw[q] / 2 * m.w(tq);
      s.accel += gw[q] / 2 * (m.R(tq).transpose() * (m.a(tq) - kG));
    }
    s.gyro += b_g;
    s.accel += b_a;
    out.push_back(s);
  }
  return out;
}

inline fusion::ImuState state_at(const Motion& m, double t) {
  fusion::ImuState x;
  x.t = t;
  x.R_world_body = m.R(t);
  x.p_world_body = m.p(t);
  x.v_world = m.v(t);
  x.g_world = kG;
  return x;
}


// Straight line along world x at speed s, height z, level.
inline Motion line(double s, double z) {
  Motion m;
  m.p = [=](double t) { return Eigen::Vector3d(s * t, 0.0, z); };
  m.v = [=](double) { return Eigen::Vector3d(s, 0.0, 0.0); };
  m.a = [=](double) { return Eigen::Vector3d::Zero().eval(); };
  m.R = [=](double) { return Eigen::Matrix3d::Identity().eval(); };
  m.w = [=](double) { return Eigen::Vector3d::Zero().eval(); };
  return m;
}

inline Eigen::Isometry3d T_world_body(const Motion& m, double t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = m.R(t);
  T.translation() = m.p(t);
  return T;
}

}  // namespace afrlio::test
