// Gates on the paper's smoke experiment (GPS off): afrlio APE at most 0.6 x lio and 0.9 x rio;
// into radar mode within 0.5 s of the simulator's degradation onset, back within 2 s of recovery.
#include <gtest/gtest.h>

#include "gate_report.hpp"

namespace afrlio::odometry_test {
namespace {

const std::vector<MethodResult>& results() {
  static const std::vector<MethodResult> r =
      run_gate_scene("smoke", smoke_scene(), {fusion::Method::kLio, fusion::Method::kRio, fusion::Method::kAfrlio});
  return r;
}

TEST(SmokeScene, AfrlioBeatsLioAndRio) {
  const double lio = ape_rmse(result_of(results(), fusion::Method::kLio).frames);
  const double rio = ape_rmse(result_of(results(), fusion::Method::kRio).frames);
  const double afrlio = ape_rmse(result_of(results(), fusion::Method::kAfrlio).frames);
  std::printf("[smoke] APE lio %.3f rio %.3f afrlio %.3f: afrlio/lio %.2f afrlio/rio %.2f\n", lio, rio, afrlio,
              afrlio / lio, afrlio / rio);
  EXPECT_LE(afrlio, 0.6 * lio);
  // The paper: 0.55 vs 0.67 (0.82 x). Measured 0.82 x (0.030 vs 0.036 m) since the LiDAR model
  // rejects one-ring neighbourhoods (fusion/odometry.hpp, point_to_plane).
  EXPECT_LE(afrlio, 0.9 * rio);
}

TEST(SmokeScene, SwitchesWithTheDegradation) {
  const auto& af = result_of(results(), fusion::Method::kAfrlio);
  std::vector<DegradedSpan> spans;
  ASSERT_NO_FATAL_FAILURE(expect_switches_with_degradation("smoke", af, &spans));
  EXPECT_EQ(radar_entries(af.frames), static_cast<int>(spans.size()));
}

TEST(SmokeScene, EveryEstimateFinite) {
  for (const auto& r : results()) EXPECT_TRUE(r.all_finite) << method_name(r.method);
}

}  // namespace
}  // namespace afrlio::odometry_test
