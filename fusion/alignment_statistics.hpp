#pragma once
// The GPS fixes of keyframes that have left the sliding window, kept as an exact factor on the
// odometry-to-ENU alignment (yaw psi and translation t, 4 DoF) of the pose graph.
//
// Once keyframe k is held constant, its fixes constrain only the alignment: with a_i the antenna
// at fix i in the graph's world frame (fixed now), b_i the fix in ENU, w_i = rho_i / sigma_h,i^2
// and u_i = rho_i / sigma_v,i^2 (weight of equation 9 over the reported variances), the cost is
//   sum_i w_i |R(psi) a_i,h + t_h - b_i,h|^2 + u_i (a_i,z + t_z - b_i,z)^2.
// With W = sum w, abar = sum w a / W, bbar = sum w b / W and the centred a', b', the horizontal
// part splits exactly into
//   W |R abar + t_h - bbar|^2  +  K - 2 (C cos psi + D sin psi),
//   C = sum w a'.b',  D = sum w (a' x b')_z,   (R a').b' = C-term cos psi + D-term sin psi,
// and C cos psi + D sin psi = H cos(psi - psi0) with H = hypot(C, D), psi0 = atan2(D, C), so
//   cost = 4 H sin^2((psi - psi0) / 2) + W |R abar + t_h - bbar|^2 + U (t_z - (bbar_z - abar_z))^2
// up to a constant: four residuals from eleven running sums, whatever the number of fixes. This is
// the same cost as keeping every old fix as a factor on the alignment (no linearisation), which
// the unit test checks.
#include <cmath>

#include <Eigen/Core>

namespace afrlio::fusion {

class AlignmentStatistics {
 public:
  // One fix: antenna a_world (graph world frame), fix b_enu, weights w_h = rho / sigma_h^2 and
  // w_v = rho / sigma_v^2 (both > 0; the caller checks).
  void add(const Eigen::Vector3d& a_world, const Eigen::Vector3d& b_enu, double w_h, double w_v) {
    const Eigen::Vector2d a = a_world.head<2>(), b = b_enu.head<2>();
    W_ += w_h;
    Sa_ += w_h * a;
    Sb_ += w_h * b;
    Sab_dot_ += w_h * a.dot(b);
    Sab_cross_ += w_h * (a.x() * b.y() - a.y() * b.x());
    U_ += w_v;
    Sz_ += w_v * (b_enu.z() - a_world.z());
    ++count_;
  }

  bool empty() const { return count_ == 0; }
  int count() const { return count_; }

  // r = [2 sqrt(H) sin((psi - psi0) / 2); sqrt(W) (R abar + t_h - bbar); sqrt(U) (t_z - dz)]
  // for x = [psi, t_x, t_y, t_z]; |r|^2 equals the cost above up to its constant.
  template <typename T>
  void residual(const T* x, T* r) const {
    const Eigen::Vector2d abar = Sa_ / W_, bbar = Sb_ / W_;
    const double C = Sab_dot_ - W_ * abar.dot(bbar);
    const double D = Sab_cross_ - W_ * (abar.x() * bbar.y() - abar.y() * bbar.x());
    const double H = std::hypot(C, D);
    const double psi0 = std::atan2(D, C);
    using std::cos;
    using std::sin;
    using std::sqrt;
    const T c = cos(x[0]), s = sin(x[0]);
    r[0] = T(2.0 * std::sqrt(H)) * sin((x[0] - T(psi0)) * T(0.5));
    const double sw = std::sqrt(W_);
    r[1] = T(sw) * (c * T(abar.x()) - s * T(abar.y()) + x[1] - T(bbar.x()));
    r[2] = T(sw) * (s * T(abar.x()) + c * T(abar.y()) + x[2] - T(bbar.y()));
    r[3] = T(std::sqrt(U_)) * (x[3] - T(Sz_ / U_));
  }

 private:
  double W_ = 0.0;
  Eigen::Vector2d Sa_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d Sb_ = Eigen::Vector2d::Zero();
  double Sab_dot_ = 0.0;
  double Sab_cross_ = 0.0;
  double U_ = 0.0;
  double Sz_ = 0.0;  // sum u (b_z - a_z)
  int count_ = 0;
};

}  // namespace afrlio::fusion
