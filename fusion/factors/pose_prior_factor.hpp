#pragma once
// Private to fusion/ (includes Ceres): a Gaussian prior on one keyframe pose, what the sliding
// window keeps of the keyframes it dropped (fusion/pose_graph.hpp).
//
// The pose T = (q, t) as in between_factor.hpp; the prior has mean T_mean = (q_m, t_m) and
// covariance Sigma (6x6, order [dtheta; dp]) of a right perturbation: R = R_m Exp(dtheta),
// t = t_m + R_m dp. It is the between-factor from the world origin to the keyframe, measured
// T_mean:  e = [ 2 vec( q_m^-1 * q ) ; R_m^T ( t - t_m ) ],  residual = L^T e,  Sigma^-1 = L L^T.
#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fusion/factors/between_factor.hpp"

namespace afrlio::fusion::factors {

class PosePriorFactor {
 public:
  PosePriorFactor(const Eigen::Quaterniond& q_mean, const Eigen::Vector3d& t_mean,
                  const Eigen::Matrix<double, 6, 6>& sqrt_information)
      : between_(q_mean, t_mean, sqrt_information) {}

  template <typename T>
  bool operator()(const T* const q_ptr, const T* const t_ptr, T* residual_ptr) const {
    const T q_origin[4] = {T(0.0), T(0.0), T(0.0), T(1.0)};  // x y z w
    const T t_origin[3] = {T(0.0), T(0.0), T(0.0)};
    return between_(q_origin, t_origin, q_ptr, t_ptr, residual_ptr);
  }

  static ceres::CostFunction* Create(const Eigen::Quaterniond& q_mean,
                                     const Eigen::Vector3d& t_mean,
                                     const Eigen::Matrix<double, 6, 6>& sqrt_information) {
    return new ceres::AutoDiffCostFunction<PosePriorFactor, 6, 4, 3>(
        new PosePriorFactor(q_mean, t_mean, sqrt_information));
  }

 private:
  BetweenFactor between_;
};

}  // namespace afrlio::fusion::factors
