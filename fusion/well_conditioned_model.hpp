#pragma once
// A measurement model restricted to the directions it constrains well: the "solution remapping"
// of Zhang, Kaess and Singh (2016, "On degeneracy of optimization-based state estimation
// problems") in the information form of the IESKF (fusion/ieskf.hpp).
//
// Why: in a plain tunnel the LiDAR's point-to-plane residuals pin the lateral and vertical
// position and the attitude as well as anywhere, and only the translation along the axis is
// degenerate (every normal is across it). Dropping the LiDAR altogether in radar mode throws the
// good directions away with the bad one; fusing it whole lets its noise-level information along
// the axis compete with the Doppler ego velocity, which is what observes that direction.
//
// With the wrapped model's pose information Lambda (6x6, [dtheta dp], H^T R^-1 H of one
// linearisation) and gradient g = H^T R^-1 r, the translation block Lambda_pp = V diag(l) V^T
// is tested as the degeneracy detector tests its normal scatter (fusion/degradation_detector.hpp):
// an eigenvector v_k whose normalised eigenvalue l_k / tr(Lambda_pp) is below the threshold is a
// degenerate direction. With e_k = [0; v_k] and the projector Pi = I - sum_k e_k e_k^T, every
// residual row h becomes h Pi, i.e.
//   Lambda' = Pi Lambda Pi,   g' = Pi g,
// so the rows carry no information along the degenerate directions and the filter's covariance
// there is what the other sensors (and the IMU) make it. The directions are chosen on the first
// linearisation of an update and kept over its iterations (one problem per Gauss-Newton solve).
// A well-conditioned linearisation is passed through unprojected (the same normal equations as
// the inner model's). Cost: two 18x18 products per linearisation with a degenerate direction.
#include <Eigen/Core>

#include "fusion/ieskf.hpp"

namespace afrlio::fusion {

// The degenerate translation directions of a [dtheta dp] information matrix (world frame, unit
// vectors in the columns of directions, count of them in count).
struct DegenerateDirections {
  Eigen::Matrix3d directions = Eigen::Matrix3d::Zero();
  int count = 0;
  double min_normalized_eigenvalue = 0.0;  // of the translation block (0 if empty)
};

// Throws std::invalid_argument if min_normalized_eigenvalue is negative or not finite. A zero or
// non-finite translation block has every direction degenerate.
DegenerateDirections degenerate_translation_directions(const Eigen::Matrix<double, 6, 6>& information,
                                                       double min_normalized_eigenvalue);

class WellConditionedModel : public MeasurementModel {
 public:
  // inner must outlive this model. Throws std::invalid_argument for a bad threshold.
  WellConditionedModel(MeasurementModel& inner, double min_normalized_eigenvalue);
  // The directions given (another sensor's view of the same degenerate geometry, e.g. the radar
  // submap's residuals in the tunnel the LiDAR found degenerate) are projected out whatever the
  // inner model's own information says. Throws std::invalid_argument for a non-finite direction.
  WellConditionedModel(MeasurementModel& inner, const DegenerateDirections& directions);

  void linearize(const NavState& x, int iteration, NormalEquations& eq) override;

  // Of the current update (set on its first linearisation).
  const DegenerateDirections& degenerate() const { return degenerate_; }

 private:
  MeasurementModel& inner_;
  double threshold_ = 0.0;
  bool fixed_ = false;  // the directions were given
  NormalEquations local_;
  DegenerateDirections degenerate_;
};

}  // namespace afrlio::fusion
