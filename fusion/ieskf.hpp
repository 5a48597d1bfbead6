#pragma once
// The iterated error-state Kalman filter of the paper's section III-C.
//
// predict:   x, P <- IMU forward propagation (fusion/imu_propagation.hpp)
// update:    equation (4), a least-squares problem with the prior, solved by Gauss-Newton on
//            the manifold (FAST-LIO2's iterated update):
//              min_dx || (x^k boxplus dx) boxminus x_prior ||^2_{P^-1} + sum_j || r_j + H_j dx ||^2_{R_j^-1}
//            With e = x^k boxminus x_prior and J = d(e)/d(dx) = blockdiag(Jr^-1(e_theta), I), the
//            prior covariance moved to the iterate's tangent space is P^k = J^-1 P J^-T and
//              dx = -(P^k^-1 + H^T R^-1 H)^-1 (P^k^-1 J^-1 e + H^T R^-1 r),   x^{k+1} = x^k boxplus dx,
//            until every |dx_i| < epsilon or max_iterations. The covariance after the last
//            iteration is P = (P^k^-1 + H^T R^-1 H)^-1, evaluated in square-root form
//            P = L (I + L^T H^T R^-1 H L)^-1 L^T with P^k = L L^T: symmetric positive definite by
//            construction and never inverts P itself (the information form, no m x m matrix).
// Residual convention: a model's residual r(x) is driven to zero; H = J_r_x w.r.t. the 18-dim
// error state (right perturbation of R), so r(x boxplus dx) ~ r + H dx.
#include <span>

#include <Eigen/Core>

#include "fusion/ieskf_config.hpp"
#include "fusion/state.hpp"

namespace afrlio::fusion {

// H^T R^-1 H and H^T R^-1 r accumulated over all residuals of one linearisation.
class NormalEquations {
 public:
  void clear();
  // One block of `rows` residuals: r (rows), H = J_r_x (rows x 18), R^-1 (rows x rows).
  // Blocks with a non-finite entry are skipped and counted in rejected().
  template <int Rows>
  void add(const Eigen::Matrix<double, Rows, 1>& r, const Eigen::Matrix<double, Rows, kStateDim>& H,
           const Eigen::Matrix<double, Rows, Rows>& R_inv);
  // A scalar residual whose Jacobian is non-zero only in the pose block [dtheta dp] (6 columns):
  // the point-to-plane case, accumulated in 6x6 without touching the rest.
  void add_pose_row(double r, const Eigen::Matrix<double, 1, 6>& J_r_pose, double inv_variance);
  // A block of `Rows` residuals whose Jacobian is non-zero only in the pose block (the radar
  // point-to-distribution case): add() with H = [J_r_pose 0], in 6x6.
  template <int Rows>
  void add_pose_block(const Eigen::Matrix<double, Rows, 1>& r, const Eigen::Matrix<double, Rows, 6>& J_r_pose,
                      const Eigen::Matrix<double, Rows, Rows>& R_inv);
  // `rows` residuals already reduced to their information H^T R^-1 H, gradient H^T R^-1 r and
  // cost r^T R^-1 r (a model that transforms another's normal equations,
  // fusion/well_conditioned_model.hpp). Skipped and counted in rejected() if not finite.
  void add_information(const StateMatrix& information, const StateVector& gradient, int rows, double cost);

  // Total information H^T R^-1 H (18x18) and gradient H^T R^-1 r.
  StateMatrix information() const;
  StateVector gradient() const;
  int rows() const { return rows_; }
  int rejected() const { return rejected_; }
  double cost() const { return cost_; }  // sum r^T R^-1 r

 private:
  StateMatrix info_ = StateMatrix::Zero();
  StateVector grad_ = StateVector::Zero();
  Eigen::Matrix<double, 6, 6> pose_info_ = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> pose_grad_ = Eigen::Matrix<double, 6, 1>::Zero();
  int rows_ = 0;
  int rejected_ = 0;
  double cost_ = 0.0;
};

// A measurement model supplies residuals, H and per-residual noise at an iterate.
class MeasurementModel {
 public:
  virtual ~MeasurementModel() = default;
  // Linearise at x (iteration = 0 on the first call of an update) and add every valid residual
  // to eq. A model may keep data associations between iterations.
  virtual void linearize(const NavState& x, int iteration, NormalEquations& eq) = 0;
};

struct UpdateReport {
  bool applied = false;     // false: nothing to update with (or a numerical failure): x, P unchanged
  bool converged = false;   // every step component below epsilon before max_iterations
  int iterations = 0;
  int residuals = 0;        // rows of the last linearisation
  int rejected = 0;         // non-finite blocks skipped in the last linearisation
  double cost = 0.0;        // sum r^T R^-1 r at the last linearisation
  StateMatrix information = StateMatrix::Zero();  // H^T R^-1 H of the last linearisation
};

class Ieskf {
 public:
  // Throws std::invalid_argument if x0 is not finite or P0 not symmetric positive definite.
  Ieskf(const NavState& x0, const StateMatrix& P0, const ImuNoise& imu_noise = {},
        const IteratedUpdateConfig& update = {});

  // Forward propagation over dt with one IMU sample (see propagate() in imu_propagation.hpp).
  // Throws std::invalid_argument for a negative or non-finite dt or a non-finite sample; the
  // state is then unchanged.
  void predict(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, double dt);

  // Equation (4) with every residual of every model in one iterated update.
  UpdateReport update(std::span<MeasurementModel* const> models);
  UpdateReport update(MeasurementModel& model);

  const NavState& state() const { return x_; }
  const StateMatrix& covariance() const { return P_; }
  void reset(const NavState& x, const StateMatrix& P);

  const ImuNoise& imu_noise() const { return imu_noise_; }
  const IteratedUpdateConfig& update_config() const { return update_config_; }

 private:
  NavState x_;
  StateMatrix P_;
  ImuNoise imu_noise_;
  IteratedUpdateConfig update_config_;
};

// J^-1 of the prior term for an iterate at e = x^k boxminus x_prior: blockdiag(Jr(e_theta), I).
StateMatrix prior_tangent_transport(const StateVector& e);

template <int Rows>
void NormalEquations::add(const Eigen::Matrix<double, Rows, 1>& r,
                          const Eigen::Matrix<double, Rows, kStateDim>& H,
                          const Eigen::Matrix<double, Rows, Rows>& R_inv) {
  if (!r.allFinite() || !H.allFinite() || !R_inv.allFinite()) {
    ++rejected_;
    return;
  }
  const Eigen::Matrix<double, kStateDim, Rows> HtRinv = H.transpose() * R_inv;
  info_.noalias() += HtRinv * H;
  grad_.noalias() += HtRinv * r;
  cost_ += r.dot(R_inv * r);
  rows_ += Rows;
}

template <int Rows>
void NormalEquations::add_pose_block(const Eigen::Matrix<double, Rows, 1>& r,
                                     const Eigen::Matrix<double, Rows, 6>& J_r_pose,
                                     const Eigen::Matrix<double, Rows, Rows>& R_inv) {
  if (!r.allFinite() || !J_r_pose.allFinite() || !R_inv.allFinite()) {
    ++rejected_;
    return;
  }
  const Eigen::Matrix<double, 6, Rows> JtRinv = J_r_pose.transpose() * R_inv;
  pose_info_.noalias() += JtRinv * J_r_pose;
  pose_grad_.noalias() += JtRinv * r;
  cost_ += r.dot(R_inv * r);
  rows_ += Rows;
}

}  // namespace afrlio::fusion
