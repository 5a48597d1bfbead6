#include "fusion/ieskf.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "fusion/imu_propagation.hpp"

namespace afrlio::fusion {
namespace {

bool is_spd(const StateMatrix& P) {
  if (!P.allFinite() || !P.isApprox(P.transpose(), 1e-9)) return false;
  Eigen::LLT<StateMatrix> llt(P);
  return llt.info() == Eigen::Success;
}

}  // namespace

void NormalEquations::clear() {
  info_.setZero();
  grad_.setZero();
  pose_info_.setZero();
  pose_grad_.setZero();
  rows_ = 0;
  rejected_ = 0;
  cost_ = 0.0;
}

void NormalEquations::add_pose_row(double r, const Eigen::Matrix<double, 1, 6>& J_r_pose,
                                   double inv_variance) {
  if (!std::isfinite(r) || !J_r_pose.allFinite() || !std::isfinite(inv_variance) || inv_variance < 0.0) {
    ++rejected_;
    return;
  }
  const Eigen::Matrix<double, 6, 1> w = J_r_pose.transpose() * inv_variance;
  pose_info_.noalias() += w * J_r_pose;
  pose_grad_.noalias() += w * r;
  cost_ += r * r * inv_variance;
  ++rows_;
}

void NormalEquations::add_information(const StateMatrix& information, const StateVector& gradient, int rows,
                                      double cost) {
  if (!information.allFinite() || !gradient.allFinite() || !std::isfinite(cost) || rows < 0) {
    ++rejected_;
    return;
  }
  info_ += information;
  grad_ += gradient;
  cost_ += cost;
  rows_ += rows;
}

StateMatrix NormalEquations::information() const {
  StateMatrix out = info_;
  out.topLeftCorner<6, 6>() += pose_info_;
  return out;
}

StateVector NormalEquations::gradient() const {
  StateVector out = grad_;
  out.head<6>() += pose_grad_;
  return out;
}

StateMatrix prior_tangent_transport(const StateVector& e) {
  StateMatrix J_inv = StateMatrix::Identity();
  J_inv.topLeftCorner<3, 3>() = so3::right_jacobian(e.segment<3>(StateIndex::kRot));
  return J_inv;
}

Ieskf::Ieskf(const NavState& x0, const StateMatrix& P0, const ImuNoise& imu_noise,
             const IteratedUpdateConfig& update)
    : imu_noise_(imu_noise), update_config_(update) {
  if (update.max_iterations < 1) {
    throw std::invalid_argument("Ieskf: max_iterations must be at least 1.");
  }
  if (!(update.convergence_epsilon > 0.0)) {
    throw std::invalid_argument("Ieskf: convergence_epsilon must be positive.");
  }
  reset(x0, P0);
}

void Ieskf::reset(const NavState& x, const StateMatrix& P) {
  if (!x.is_finite()) throw std::invalid_argument("Ieskf: the state has a non-finite entry.");
  if (!is_spd(P)) {
    throw std::invalid_argument("Ieskf: the covariance is not symmetric positive definite.");
  }
  x_ = x;
  P_ = P;
}

void Ieskf::predict(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, double dt) {
  propagate(x_, P_, gyro, accel, dt, imu_noise_);  // strong guarantee: throws before writing
}

UpdateReport Ieskf::update(MeasurementModel& model) {
  MeasurementModel* models[] = {&model};
  return update(std::span<MeasurementModel* const>(models));
}

UpdateReport Ieskf::update(std::span<MeasurementModel* const> models) {
  UpdateReport report;
  const NavState x_prior = x_;
  NavState x = x_prior;
  NavState x_accepted = x_prior;
  StateMatrix P_accepted = P_;
  NormalEquations eq;
  const StateMatrix Id = StateMatrix::Identity();

  for (int it = 0; it < update_config_.max_iterations; ++it) {
    eq.clear();
    for (MeasurementModel* model : models) {
      if (model != nullptr) model->linearize(x, it, eq);
    }
    if (eq.rows() == 0) break;  // nothing (left) to update with: keep the last accepted iterate

    const StateMatrix Lambda = eq.information();  // H^T R^-1 H
    const StateVector g = eq.gradient();          // H^T R^-1 r
    const StateVector e = x.boxminus(x_prior);
    const StateMatrix J_inv = prior_tangent_transport(e);
    const StateMatrix P_k = J_inv * P_ * J_inv.transpose();

    Eigen::LLT<StateMatrix> llt_P(0.5 * (P_k + P_k.transpose()));
    if (llt_P.info() != Eigen::Success) break;
    const StateMatrix L = llt_P.matrixL();
    const StateMatrix A = Id + L.transpose() * Lambda * L;  // >= I: well conditioned
    Eigen::LLT<StateMatrix> llt_A(A);
    if (llt_A.info() != Eigen::Success) break;
    // dx = -L A^-1 (L^-1 J^-1 e + L^T g)
    const StateVector prior_whitened = L.triangularView<Eigen::Lower>().solve(J_inv * e);
    const StateVector dx = -L * llt_A.solve(prior_whitened + L.transpose() * g);
    StateMatrix P_post = L * llt_A.solve(L.transpose());
    P_post = 0.5 * (P_post + P_post.transpose()).eval();
    if (!dx.allFinite() || !P_post.allFinite()) break;

    x = x.boxplus(dx);
    if (!x.is_finite()) break;
    x_accepted = x;
    P_accepted = P_post;
    report.applied = true;
    report.iterations = it + 1;
    report.residuals = eq.rows();
    report.rejected = eq.rejected();
    report.cost = eq.cost();
    report.information = Lambda;
    if ((dx.array().abs() < update_config_.convergence_epsilon).all()) {
      report.converged = true;
      break;
    }
  }
  if (report.applied) {
    x_ = x_accepted;
    P_ = P_accepted;
  } else {
    report.residuals = eq.rows();
    report.rejected = eq.rejected();
  }
  return report;
}

}  // namespace afrlio::fusion
