// Issue 6: no false switch to radar where the only surfaces facing along the road are far walls
// (fusion/degeneracy_evidence.hpp). The simulator's truth must call every scan healthy; afrlio
// must then stay in LiDAR mode throughout. With the scan-only k = 5 scatter
// (odometry_probe far_wall --deg-scan-only) it switched to radar.
#include <gtest/gtest.h>

#include <algorithm>

#include "gate_report.hpp"

namespace afrlio::odometry_test {
namespace {

const std::vector<MethodResult>& results() {
  static const std::vector<MethodResult> r =
      run_gate_scene("far_wall", far_wall_scene(), {fusion::Method::kLio, fusion::Method::kAfrlio});
  return r;
}

TEST(FarWallScene, TruthHealthyAlongTheRoad) {
  const auto& af = result_of(results(), fusion::Method::kAfrlio);
  ASSERT_GT(af.frames.size(), 50u);
  double lowest = 1.0;
  for (const auto& f : af.frames) {
    EXPECT_FALSE(f.truth_degraded) << "at t = " << f.t;
    lowest = std::min(lowest, f.truth_min_eigenvalue);
  }
  std::printf("[far_wall] lowest truth eigenvalue %.4f (threshold 0.01)\n", lowest);
}

TEST(FarWallScene, NoFalseSwitch) {
  const auto& af = result_of(results(), fusion::Method::kAfrlio);
  EXPECT_EQ(af.counters.switches, 0u);
  double lowest = 1.0;
  for (const auto& f : af.frames) {
    EXPECT_EQ(f.mode, fusion::Mode::kLidar) << "at t = " << f.t;
    lowest = std::min(lowest, f.report.min_normalized_eigenvalue);
  }
  std::printf("[far_wall] lowest estimated eigenvalue %.4f\n", lowest);
}

TEST(FarWallScene, AfrlioAsAccurateAsLio) {
  const double lio = ape_rmse(result_of(results(), fusion::Method::kLio).frames);
  const double afrlio = ape_rmse(result_of(results(), fusion::Method::kAfrlio).frames);
  std::printf("[far_wall] APE lio %.3f afrlio %.3f\n", lio, afrlio);
  EXPECT_LE(afrlio, 1.05 * lio + 0.005);
}

}  // namespace
}  // namespace afrlio::odometry_test
