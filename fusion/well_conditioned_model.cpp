#include "fusion/well_conditioned_model.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace afrlio::fusion {

DegenerateDirections degenerate_translation_directions(const Eigen::Matrix<double, 6, 6>& information,
                                                       double min_normalized_eigenvalue) {
  if (!(min_normalized_eigenvalue >= 0.0) || !std::isfinite(min_normalized_eigenvalue)) {
    throw std::invalid_argument("degenerate_translation_directions: the threshold must be finite and non-negative.");
  }
  DegenerateDirections out;
  const Eigen::Matrix3d A = information.bottomRightCorner<3, 3>();
  const double trace = A.trace();
  if (!A.allFinite() || !(trace > 0.0)) {
    out.directions.setIdentity();
    out.count = 3;
    return out;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(0.5 * (A + A.transpose()));
  out.min_normalized_eigenvalue = std::max(0.0, es.eigenvalues()(0) / trace);
  for (int k = 0; k < 3; ++k) {  // ascending eigenvalues
    if (!(es.eigenvalues()(k) / trace < min_normalized_eigenvalue)) break;
    out.directions.col(out.count++) = es.eigenvectors().col(k).normalized();
  }
  return out;
}

WellConditionedModel::WellConditionedModel(MeasurementModel& inner, double min_normalized_eigenvalue)
    : inner_(inner), threshold_(min_normalized_eigenvalue) {
  if (!(min_normalized_eigenvalue >= 0.0) || !std::isfinite(min_normalized_eigenvalue)) {
    throw std::invalid_argument("WellConditionedModel: the threshold must be finite and non-negative.");
  }
}

WellConditionedModel::WellConditionedModel(MeasurementModel& inner, const DegenerateDirections& directions)
    : inner_(inner), fixed_(true), degenerate_(directions) {
  if (directions.count < 0 || directions.count > 3 || !directions.directions.allFinite()) {
    throw std::invalid_argument("WellConditionedModel: the given directions must be 0..3 finite vectors.");
  }
  for (int k = 0; k < degenerate_.count; ++k) degenerate_.directions.col(k).normalize();
}

void WellConditionedModel::linearize(const NavState& x, int iteration, NormalEquations& eq) {
  local_.clear();
  inner_.linearize(x, iteration, local_);
  if (iteration == 0 && !fixed_) degenerate_ = DegenerateDirections{};
  if (local_.rows() == 0) return;
  const StateMatrix information = local_.information();
  const StateVector gradient = local_.gradient();
  if (iteration == 0 && !fixed_) {
    degenerate_ = degenerate_translation_directions(information.topLeftCorner<6, 6>(), threshold_);
  }
  if (degenerate_.count == 0) {
    eq.add_information(information, gradient, local_.rows(), local_.cost());
    return;
  }
  // Pi = I - sum_k e_k e_k^T with e_k = [0; v_k] in the position block.
  StateMatrix Pi = StateMatrix::Identity();
  const auto D = degenerate_.directions.leftCols(degenerate_.count);
  Pi.block<3, 3>(StateIndex::kPos, StateIndex::kPos) -= D * D.transpose();
  eq.add_information(Pi * information * Pi, Pi * gradient, local_.rows(), local_.cost());
}

}  // namespace afrlio::fusion
