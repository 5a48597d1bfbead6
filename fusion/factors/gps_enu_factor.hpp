#pragma once
// Private to fusion/ (includes Ceres): the weighted GPS position factor of equation (9), measured
// in the GNSS local ENU frame through the odometry-to-ENU alignment, which the graph estimates
// with the poses.
//
// A fix at time t_g measures the antenna at p_enu with the reported sigmas (sigma_h east and
// north, sigma_v up). It is tied to keyframe k through the odometry: p_k_point is the antenna at
// t_g in keyframe k's body frame (T_odom_k^-1 T_odom(t_g) p_body_antenna), so interpolation costs
// no extra state. The alignment block is x_a = [psi, t_x, t_y, t_z]: T_enu_world = (R_z(psi), t).
//
// Error (3x1):  e = R_z(psi) (R_k p_k_point + t_k) + t - p_enu
//   residual = sqrt(rho) diag(1/sigma_h, 1/sigma_h, 1/sigma_v) e, so the cost is
//   rho |e|^2_Sigma^-1 / 2: rho in [0, 1] is the weight of equation (9) (1 for a normal fix, the
//   smoothed rho_k of equation (8) for an uncertain one).
#include <cmath>

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace afrlio::fusion::factors {

// e = R_z(psi) (R_k p_k_point + t_k) + t - p_enu, with x_a = [psi, t_x, t_y, t_z].
template <typename T>
Eigen::Matrix<T, 3, 1> enu_error(const T* const q_k_ptr, const T* const t_k_ptr, const T* const x_a,
                                 const Eigen::Vector3d& p_k_point, const Eigen::Vector3d& p_enu) {
  using std::cos;
  using std::sin;
  const Eigen::Map<const Eigen::Quaternion<T>> q_k(q_k_ptr);
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_k(t_k_ptr);
  const Eigen::Matrix<T, 3, 1> p_world = q_k * p_k_point.template cast<T>() + t_k;
  const T c = cos(x_a[0]), s = sin(x_a[0]);
  Eigen::Matrix<T, 3, 1> e;
  e.x() = c * p_world.x() - s * p_world.y() + x_a[1] - T(p_enu.x());
  e.y() = s * p_world.x() + c * p_world.y() + x_a[2] - T(p_enu.y());
  e.z() = p_world.z() + x_a[3] - T(p_enu.z());
  return e;
}

// What both GPS position factors know of a fix: the antenna in keyframe k's body frame, the fix
// and the weighted inverse sigmas, sqrt(rho) diag(1/sigma_h, 1/sigma_h, 1/sigma_v).
struct GpsFixTerms {
  GpsFixTerms(const Eigen::Vector3d& p_k_point_in, const Eigen::Vector3d& p_enu_in, double sigma_h,
              double sigma_v, double weight)
      : p_k_point(p_k_point_in),
        p_enu(p_enu_in),
        scale(std::sqrt(weight) / sigma_h, std::sqrt(weight) / sigma_h, std::sqrt(weight) / sigma_v) {}

  // residual = scale (e + offset), e = enu_error(...) above.
  template <typename T>
  void residual(const T* const q_k_ptr, const T* const t_k_ptr, const T* const x_a,
                const Eigen::Matrix<T, 3, 1>& offset, T* residual_ptr) const {
    const Eigen::Matrix<T, 3, 1> e = enu_error(q_k_ptr, t_k_ptr, x_a, p_k_point, p_enu) + offset;
    Eigen::Map<Eigen::Matrix<T, 3, 1>> residual(residual_ptr);
    residual = scale.template cast<T>().cwiseProduct(e);
  }

  Eigen::Vector3d p_k_point;
  Eigen::Vector3d p_enu;
  Eigen::Vector3d scale;
};

class GpsEnuFactor {
 public:
  GpsEnuFactor(const Eigen::Vector3d& p_k_point, const Eigen::Vector3d& p_enu, double sigma_h,
               double sigma_v, double weight)
      : fix_(p_k_point, p_enu, sigma_h, sigma_v, weight) {}

  template <typename T>
  bool operator()(const T* const q_k_ptr, const T* const t_k_ptr, const T* const x_a,
                  T* residual_ptr) const {
    fix_.residual(q_k_ptr, t_k_ptr, x_a, Eigen::Matrix<T, 3, 1>::Zero().eval(), residual_ptr);
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& p_k_point, const Eigen::Vector3d& p_enu,
                                     double sigma_h, double sigma_v, double weight) {
    return new ceres::AutoDiffCostFunction<GpsEnuFactor, 3, 4, 3, 4>(
        new GpsEnuFactor(p_k_point, p_enu, sigma_h, sigma_v, weight));
  }

 private:
  GpsFixTerms fix_;
};

}  // namespace afrlio::fusion::factors
