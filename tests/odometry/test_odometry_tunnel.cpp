// Gates on a long plain tunnel (GPS off): afrlio APE at most 0.5 x lio; the switch follows the
// simulator's degradation truth (geometry: nothing constrains the motion along the axis).
#include <gtest/gtest.h>

#include "gate_report.hpp"

namespace afrlio::odometry_test {
namespace {

const std::vector<MethodResult>& results() {
  static const std::vector<MethodResult> r =
      run_gate_scene("tunnel", tunnel_scene(), {fusion::Method::kLio, fusion::Method::kAfrlio});
  return r;
}

TEST(TunnelScene, AfrlioAtMostHalfOfLio) {
  const double lio = ape_rmse(result_of(results(), fusion::Method::kLio).frames);
  const double afrlio = ape_rmse(result_of(results(), fusion::Method::kAfrlio).frames);
  std::printf("[tunnel] APE lio %.3f afrlio %.3f: afrlio/lio %.2f\n", lio, afrlio, afrlio / lio);
  EXPECT_LE(afrlio, 0.5 * lio);
}

TEST(TunnelScene, SwitchesWithTheDegradation) {
  const auto& af = result_of(results(), fusion::Method::kAfrlio);
  expect_switches_with_degradation("tunnel", af);
}

TEST(TunnelScene, EveryEstimateFinite) {
  for (const auto& r : results()) EXPECT_TRUE(r.all_finite) << method_name(r.method);
}

}  // namespace
}  // namespace afrlio::odometry_test
