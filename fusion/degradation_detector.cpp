#include "fusion/degradation_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace afrlio::fusion {
namespace {

// threshold / (threshold + value): 1 at value 0, 0.5 at the threshold, towards 0 above it.
double below_score(double value, double threshold) {
  if (!(threshold > 0.0)) return 0.0;
  if (!(value >= 0.0)) return 1.0;  // also NaN
  return threshold / (threshold + value);
}

}  // namespace

double min_normalized_translation_eigenvalue(const Eigen::Matrix<double, 6, 6>& information) {
  return min_normalized_eigenvalue(information.bottomRightCorner<3, 3>());
}

double min_normalized_eigenvalue(const Eigen::Matrix3d& A) {
  if (!A.allFinite()) return 0.0;
  const double trace = A.trace();
  if (!(trace > 0.0)) return 0.0;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(0.5 * (A + A.transpose()), Eigen::EigenvaluesOnly);
  return std::max(0.0, es.eigenvalues()(0) / trace);
}

DegradationDetector::DegradationDetector(const DegradationConfig& config) : config_(config) {
  if (!(config.min_feature_ratio >= 0.0) || !(config.min_normalized_eigenvalue >= 0.0) ||
      !(config.min_match_ratio >= 0.0) || config.min_points < 0 || !(config.near_range >= 0.0) ||
      !(config.max_near_ratio >= 0.0)) {
    throw std::invalid_argument("DegradationDetector: thresholds must be non-negative.");
  }
  if (config.frames_to_degrade < 1 || config.frames_to_recover < 1) {
    throw std::invalid_argument("DegradationDetector: frames_to_degrade and frames_to_recover must be at least 1.");
  }
}

void DegradationDetector::reset() {
  degraded_ = false;
  run_ = 0;
}

DegradationVerdict DegradationDetector::assess(const DegradationEvidence& e) const {
  DegradationVerdict v;
  const double s_points = below_score(static_cast<double>(e.points), static_cast<double>(config_.min_points));
  const double s_features = below_score(e.feature_ratio, config_.min_feature_ratio);
  const double s_matches = below_score(e.match_ratio, config_.min_match_ratio);
  const double s_geometry = below_score(e.min_normalized_eigenvalue, config_.min_normalized_eigenvalue);
  // Piecewise linear: 0 without near points, 0.5 at max_near_ratio, 1 when all are near.
  const double m = std::clamp(config_.max_near_ratio, 1e-9, 1.0 - 1e-9);
  const double near = std::clamp(e.near_ratio, 0.0, 1.0);
  const double s_near = near <= m ? 0.5 * near / m : 0.5 + 0.5 * (near - m) / (1.0 - m);
  v.score = std::max({s_points, s_near, s_features, s_matches, s_geometry});
  v.frame_degraded = static_cast<int>(e.points) < config_.min_points || e.near_ratio > config_.max_near_ratio ||
                     e.feature_ratio < config_.min_feature_ratio ||
                     e.match_ratio < config_.min_match_ratio ||
                     e.min_normalized_eigenvalue < config_.min_normalized_eigenvalue ||
                     std::isnan(e.feature_ratio + e.match_ratio + e.min_normalized_eigenvalue);
  v.degraded = degraded_;
  return v;
}

DegradationVerdict DegradationDetector::update(const DegradationEvidence& e) {
  DegradationVerdict v = assess(e);
  if (v.frame_degraded != degraded_) {
    ++run_;
    const int needed = degraded_ ? config_.frames_to_recover : config_.frames_to_degrade;
    if (run_ >= needed) {
      degraded_ = !degraded_;
      run_ = 0;
      v.changed = true;
    }
  } else {
    run_ = 0;
  }
  v.degraded = degraded_;
  return v;
}

}  // namespace afrlio::fusion
