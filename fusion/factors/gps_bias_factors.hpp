#pragma once
// Private to fusion/ (includes Ceres): the GPS error's slow part as a state, for the smoothing of
// the whole trajectory (PoseGraph::smoothed_poses).
//
// A receiver's fix error is not white: the atmosphere's delays, the orbit and clock residuals and
// the re-convergence after an outage drift over tens of seconds, and 5 fixes a second that share
// one such error are not 5 independent measurements. Each fix j gets a bias b_j (ENU, 3x1), a
// first-order Gauss-Markov process with correlation time tau and stationary sigma s_b per axis:
//   b_j = phi b_(j-1) + w,  phi = exp(-(t_j - t_(j-1)) / tau),  w ~ N(0, (1 - phi^2) s_b^2),
//   b_first ~ N(0, s_b^2),
// and the fix measures the antenna plus its bias with the remaining, white, sigma s_w:
//   e = R_z(psi) (R_k p_k_point + t_k) + t + b_j - p_enu,  residual = sqrt(rho) e / s_w.
// With s_b^2 + s_w^2 the reported variance, a single fix is weighed as the receiver says, but a
// run of fixes can only pin the trajectory to the bias's uncertainty, not to s / sqrt(n). After
// an outage (phi -> 0) the bias is new: the fixes after a tunnel correct the drift inside it.
#include <cmath>

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fusion/factors/gps_enu_factor.hpp"

namespace afrlio::fusion::factors {

// Residual (3): sqrt(rho) diag(1/s_wh, 1/s_wh, 1/s_wv) (R_z(psi) (R_k p + t_k) + t + b - p_enu).
// Parameters: q_k (4), t_k (3), x_a = [psi, t_x, t_y, t_z] (4), b (3).
class GpsBiasedEnuFactor {
 public:
  GpsBiasedEnuFactor(const Eigen::Vector3d& p_k_point, const Eigen::Vector3d& p_enu,
                     double sigma_h, double sigma_v, double weight)
      : fix_(p_k_point, p_enu, sigma_h, sigma_v, weight) {}

  template <typename T>
  bool operator()(const T* const q_k_ptr, const T* const t_k_ptr, const T* const x_a,
                  const T* const b, T* residual_ptr) const {
    fix_.residual(q_k_ptr, t_k_ptr, x_a, Eigen::Matrix<T, 3, 1>(Eigen::Map<const Eigen::Matrix<T, 3, 1>>(b)),
                  residual_ptr);
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& p_k_point, const Eigen::Vector3d& p_enu,
                                     double sigma_h, double sigma_v, double weight) {
    return new ceres::AutoDiffCostFunction<GpsBiasedEnuFactor, 3, 4, 3, 4, 3>(
        new GpsBiasedEnuFactor(p_k_point, p_enu, sigma_h, sigma_v, weight));
  }

 private:
  GpsFixTerms fix_;
};

// Residual (3): diag(1/d) (b_cur - phi b_prev), d = s_b sqrt(1 - phi^2) per axis (the
// Gauss-Markov step), or diag(1/s_b) b for the first bias (its stationary prior: one parameter).
class GaussMarkovFactor {
 public:
  GaussMarkovFactor(double phi, const Eigen::Vector3d& inv_sigma)
      : phi_(phi), inv_sigma_(inv_sigma) {}

  template <typename T>
  bool operator()(const T* const b_prev, const T* const b_cur, T* residual) const {
    for (int i = 0; i < 3; ++i) residual[i] = T(inv_sigma_(i)) * (b_cur[i] - T(phi_) * b_prev[i]);
    return true;
  }

  static ceres::CostFunction* Create(double phi, const Eigen::Vector3d& inv_sigma) {
    return new ceres::AutoDiffCostFunction<GaussMarkovFactor, 3, 3, 3>(
        new GaussMarkovFactor(phi, inv_sigma));
  }

 private:
  double phi_;
  Eigen::Vector3d inv_sigma_;
};

class BiasPriorFactor {
 public:
  explicit BiasPriorFactor(const Eigen::Vector3d& inv_sigma) : inv_sigma_(inv_sigma) {}

  template <typename T>
  bool operator()(const T* const b, T* residual) const {
    for (int i = 0; i < 3; ++i) residual[i] = T(inv_sigma_(i)) * b[i];
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& inv_sigma) {
    return new ceres::AutoDiffCostFunction<BiasPriorFactor, 3, 3>(new BiasPriorFactor(inv_sigma));
  }

 private:
  Eigen::Vector3d inv_sigma_;
};

}  // namespace afrlio::fusion::factors
