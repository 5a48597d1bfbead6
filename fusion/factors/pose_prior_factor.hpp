#pragma once
// Private to fusion/ (includes Ceres): a Gaussian prior on one keyframe pose, what the sliding
// window keeps of the keyframes it dropped (fusion/pose_graph.hpp).
//
// The pose T = (q, t) as in between_factor.hpp; the prior has mean T_mean = (q_m, t_m) and
// covariance Sigma (6x6, order [dtheta; dp]) of a right perturbation: R = R_m Exp(dtheta),
// t = t_m + R_m dp. It is the between-factor from the world origin to the keyframe:
//   e = [ 2 vec( q_m^-1 * q ) ; R_m^T ( t - t_m ) ],   residual = L^T e,  Sigma^-1 = L L^T.
#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace afrlio::fusion::factors {

class PosePriorFactor {
 public:
  PosePriorFactor(const Eigen::Quaterniond& q_mean, const Eigen::Vector3d& t_mean,
                  const Eigen::Matrix<double, 6, 6>& sqrt_information)
      : q_mean_(q_mean.normalized()), t_mean_(t_mean), sqrt_information_(sqrt_information) {}

  template <typename T>
  bool operator()(const T* const q_ptr, const T* const t_ptr, T* residual_ptr) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_ptr);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(t_ptr);
    const Eigen::Quaternion<T> q_mean_inv = q_mean_.conjugate().template cast<T>();
    Eigen::Matrix<T, 6, 1> e;
    e.template head<3>() = T(2.0) * (q_mean_inv * q).vec();
    e.template tail<3>() = q_mean_inv * (t - t_mean_.template cast<T>());
    Eigen::Map<Eigen::Matrix<T, 6, 1>> residual(residual_ptr);
    residual = sqrt_information_.template cast<T>() * e;
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Quaterniond& q_mean,
                                     const Eigen::Vector3d& t_mean,
                                     const Eigen::Matrix<double, 6, 6>& sqrt_information) {
    return new ceres::AutoDiffCostFunction<PosePriorFactor, 6, 4, 3>(
        new PosePriorFactor(q_mean, t_mean, sqrt_information));
  }

  EIGEN_MAKE_ALIGNED_OPERATOR_NEW

 private:
  Eigen::Quaterniond q_mean_;
  Eigen::Vector3d t_mean_;
  Eigen::Matrix<double, 6, 6> sqrt_information_;
};

}  // namespace afrlio::fusion::factors
