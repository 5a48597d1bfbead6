#include "fusion/gps_gate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

namespace afrlio::fusion {

const char* to_string(GpsClass cls) {
  switch (cls) {
    case GpsClass::kNone: return "none";
    case GpsClass::kNormal: return "normal";
    case GpsClass::kUncertain: return "uncertain";
    case GpsClass::kAbnormal: return "abnormal";
  }
  return "none";
}

double chi_square_statistic(const Vector6d& e, const Matrix6d& A) {
  if (!e.allFinite()) {
    throw std::invalid_argument("chi_square_statistic: the residual e is not finite.");
  }
  if (!A.allFinite() || (A - A.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + A.norm())) {
    throw std::invalid_argument(
        "chi_square_statistic: the covariance A is not finite and symmetric.");
  }
  const Eigen::LLT<Matrix6d> llt(A);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("chi_square_statistic: the covariance A is not positive definite.");
  }
  // lambda = e^T A^-1 e = |L^-1 e|^2 with A = L L^T.
  const Vector6d z = llt.matrixL().solve(e);
  return z.squaredNorm();
}

GpsClass classify(double lambda, double t_min, double t_max) {
  if (!std::isfinite(lambda)) return GpsClass::kNone;
  if (lambda < t_min) return GpsClass::kNormal;
  if (lambda <= t_max) return GpsClass::kUncertain;
  return GpsClass::kAbnormal;
}

double instantaneous_weight(double lambda, double t_min, double t_max) {
  switch (classify(lambda, t_min, t_max)) {
    case GpsClass::kNormal: return 1.0;
    case GpsClass::kUncertain: {
      // f_6(lambda) / f_6(t_min), f_6(x) ~ x^2 exp(-x/2) the chi-square(6) density.
      const double r = lambda / t_min;
      return std::min(1.0, r * r * std::exp(-0.5 * (lambda - t_min)));
    }
    default: return 0.0;
  }
}

GpsGate::GpsGate(GpsPolicy policy, const GateConfig& config) : policy_(policy), config_(config) {
  if (!(config.t_min > 0.0 && config.t_max > config.t_min) ||
      !(config.alpha > 0.0 && config.alpha < 1.0)) {
    throw std::invalid_argument("GpsGate: needs 0 < t_min < t_max and 0 < alpha < 1.");
  }
}

void GpsGate::reset() {
  has_last_ = false;
  chain_ = 0;
}

GateDecision GpsGate::decide(const GateInput& input) {
  GateDecision d;
  switch (policy_) {
    case GpsPolicy::kOff: d.cls = GpsClass::kNone; break;
    case GpsPolicy::kConstant:
      // The test is reported, never used: every fix at nominal weight, each one the reference
      // of the next (consecutive epochs).
      d.cls = classify(input.lambda, config_.t_min, config_.t_max);
      d.weight = 1.0;
      d.becomes_reference = true;
      d.rho = 1.0;
      break;
    case GpsPolicy::kThreshold: {
      // One threshold; an accepted fix is trusted at full weight and becomes the reference.
      const bool first = !std::isfinite(input.lambda);
      const bool accept = first || input.lambda <= config_.t_threshold;
      d.cls = first ? GpsClass::kNone : (accept ? GpsClass::kNormal : GpsClass::kAbnormal);
      d.weight = accept ? 1.0 : 0.0;
      d.becomes_reference = accept;
      d.rho = d.weight;
      break;
    }
    case GpsPolicy::kAdaptive: d = decide_adaptive(input); break;
  }
  has_last_ = true;
  t_last_ = input.t;
  return d;
}

GateDecision GpsGate::decide_adaptive(const GateInput& input) {
  GateDecision d;
  // An outage: the GPS weight restarts from zero and comes back through equation (8), so the
  // fused position is pulled back gradually, not in one jump.
  if (has_last_ && input.t - t_last_ > config_.outage_gap_s) start_probation(input.t);
  if (!std::isfinite(input.lambda)) {
    // No reference yet: this fix becomes it, without entering the graph.
    d.cls = GpsClass::kNone;
    d.becomes_reference = true;
    d.rho = rho_;
    d.probation = probation_;
    return d;
  }
  d.cls = classify(input.lambda, config_.t_min, config_.t_max);
  // On probation the reference is old and its test loose: a fix that steps away from the last
  // fix the graph took (a multipath burst starting) stays out, and its zero enters equation (8),
  // so the ramp falls back while the burst lasts.
  const bool step = std::isfinite(input.lambda_step) && input.lambda_step > config_.t_max;
  const double w =
      (probation_ && step) ? 0.0 : instantaneous_weight(input.lambda, config_.t_min, config_.t_max);
  rho_ = config_.alpha * w + (1.0 - config_.alpha) * rho_;  // equation (8)
  switch (d.cls) {
    case GpsClass::kNormal: d.weight = probation_ ? rho_ : 1.0; break;
    case GpsClass::kUncertain: d.weight = rho_; break;
    default: d.weight = 0.0; break;
  }
  if (w == 0.0) d.weight = 0.0;
  if (probation_ && rho_ >= config_.full_weight_rho &&
      input.t - t_probation_start_ >= config_.probation_min_s) {
    probation_ = false;
  }
  // Only a trusted fix is a reference: an uncertain one, or one on probation, would let a biased
  // fix vouch for the biased fixes after it.
  d.becomes_reference = d.cls == GpsClass::kNormal && !probation_;

  // Recovery: a long run of fixes that fail the test (abnormal or uncertain) but agree with each
  // other says the reference (or the odometry since it) is wrong, not the GPS: restart from the
  // newest fix, on probation.
  if (d.cls != GpsClass::kNormal) {
    const bool consistent =
        std::isfinite(input.lambda_chain) && input.lambda_chain <= config_.t_max;
    chain_ = consistent ? chain_ + 1 : 1;
    if (chain_ >= config_.recovery_fixes) {
      d.becomes_reference = true;
      start_probation(input.t);
    }
  } else {
    chain_ = 0;
  }
  d.rho = rho_;
  d.probation = probation_;
  return d;
}

void GpsGate::start_probation(double t) {
  rho_ = 0.0;
  probation_ = true;
  t_probation_start_ = t;
  chain_ = 0;
}

}  // namespace afrlio::fusion
