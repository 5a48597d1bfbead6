#pragma once
// The chi-square GPS gate of the paper's section III-D.
//
// Equation (5): e_k = [dp_RLIO - dp_GPS ; v_radar - v_GPS] (6x1), both in the same world frame,
//   dp over the interval from the reference fix to fix k.
// Equation (6): lambda_k = e_k^T A^-1 e_k, A the full 6x6 covariance of e_k.
// Equation (7): Normal if lambda < T_min, Uncertain if T_min <= lambda <= T_max, Abnormal above.
// Equation (8): rho_k = alpha w_k + (1 - alpha) rho_(k-1). The paper writes "alpha e_k"; the scalar
//   smoothed here is the instantaneous weight
//     w_k = 1                              (Normal)
//     w_k = f_6(lambda_k) / f_6(T_min)     (Uncertain)
//     w_k = 0                              (Abnormal)
//   with f_6(x) ~ x^2 exp(-x/2) the chi-square(6) density: the likelihood of the inlier
//   hypothesis relative to its value at T_min, decreasing on [T_min, T_max] (x > 4): 1 at
//   T_min = 12.59, 0.43 at 15, 0.22 at 16.81, 0.023 at T_max = 22.46.
//   rho is updated at every considered fix: a running trust in the GPS in [0, 1].
// Equation (9): the GPS factor's squared residual is multiplied by the weight given here.
//
// This class holds only the decision logic (policies, rho, probation after an outage, recovery);
// the caller computes the statistics from the odometry and the fixes.
#include <limits>

#include <Eigen/Core>

#include "fusion/backend_config.hpp"

namespace afrlio::fusion {

enum class GpsClass { kNone, kNormal, kUncertain, kAbnormal };

// "none" | "normal" | "uncertain" | "abnormal" (the gps_class column of timeline.csv).
const char* to_string(GpsClass cls);

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Equation (6). Throws std::invalid_argument when A is not symmetric positive definite or e is
// not finite.
double chi_square_statistic(const Vector6d& e, const Matrix6d& A);

// Equation (7).
GpsClass classify(double lambda, double t_min, double t_max);

// The w_k of equation (8) (see the top of this file).
double instantaneous_weight(double lambda, double t_min, double t_max);

// What the caller knows about one fix.
struct GateInput {
  double t = 0.0;
  // lambda against the current reference fix (equation 6); NaN when there is no reference.
  double lambda = 0.0;
  // lambda against the previous considered fix (short baseline), used by recovery; NaN if none.
  double lambda_chain = 0.0;
  // lambda against the last fix that entered the graph (short baseline), used on probation to
  // tell a step (a multipath burst starting) from the fixes around it; NaN if none.
  double lambda_step = std::numeric_limits<double>::quiet_NaN();
};

struct GateDecision {
  GpsClass cls = GpsClass::kNone;
  double weight = 0.0;             // multiplies the GPS factor's squared residual; 0 = left out
  bool becomes_reference = false;  // the next fixes' dp starts here
  double rho = 0.0;                // the smoothed weight after this fix (adaptive)
  bool probation = false;          // after an outage or a recovery, until rho is back near 1
};

class GpsGate {
 public:
  GpsGate(GpsPolicy policy, const GateConfig& config);

  // Decide on one fix. Fixes must come in time order.
  GateDecision decide(const GateInput& input);

  // Forget the time of the last fix (the next one is treated as after an outage).
  void reset();

  double rho() const { return rho_; }
  bool on_probation() const { return probation_; }

 private:
  GateDecision decide_adaptive(const GateInput& input);
  void start_probation(double t);

  GpsPolicy policy_;
  GateConfig config_;
  double rho_ = 0.0;
  bool probation_ = true;  // the first fixes after the alignment ramp in like after an outage
  double t_probation_start_ = 0.0;
  bool has_last_ = false;
  double t_last_ = 0.0;
  int chain_ = 0;  // consecutive abnormal fixes consistent with each other
};

}  // namespace afrlio::fusion
