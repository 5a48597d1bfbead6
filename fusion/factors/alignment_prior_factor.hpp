#pragma once
// Private to fusion/ (includes Ceres): the fixes of keyframes that left the sliding window, as one
// exact factor on the alignment block x_a = [psi, t_x, t_y, t_z] (fusion/alignment_statistics.hpp
// derives the four residuals).
#include <ceres/autodiff_cost_function.h>

#include "fusion/alignment_statistics.hpp"

namespace afrlio::fusion::factors {

class AlignmentPriorFactor {
 public:
  explicit AlignmentPriorFactor(const AlignmentStatistics& stats) : stats_(stats) {}

  template <typename T>
  bool operator()(const T* const x_a, T* residual) const {
    stats_.residual(x_a, residual);
    return true;
  }

  static ceres::CostFunction* Create(const AlignmentStatistics& stats) {
    return new ceres::AutoDiffCostFunction<AlignmentPriorFactor, 4, 4>(
        new AlignmentPriorFactor(stats));
  }

 private:
  AlignmentStatistics stats_;
};

}  // namespace afrlio::fusion::factors
