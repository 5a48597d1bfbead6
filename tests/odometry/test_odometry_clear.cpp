// Gates on a clear (static, smoke-free) scene, GPS off: lio drift at most 0.5% of the distance,
// afrlio APE within 5% of lio, and no false switch to radar.
#include <gtest/gtest.h>

#include "gate_report.hpp"

namespace afrlio::odometry_test {
namespace {

const std::vector<MethodResult>& results() {
  static const std::vector<MethodResult> r =
      run_gate_scene("clear", clear_scene(), {fusion::Method::kLio, fusion::Method::kAfrlio});
  return r;
}

TEST(ClearScene, LioDriftAtMostHalfAPercentOfDistance) {
  const auto& lio = result_of(results(), fusion::Method::kLio);
  const double length = path_length(lio.frames);
  ASSERT_GT(length, 50.0);
  EXPECT_LE(end_drift(lio.frames), 0.005 * length);
}

TEST(ClearScene, AfrlioWithinFivePercentOfLio) {
  const double lio = ape_rmse(result_of(results(), fusion::Method::kLio).frames);
  const double afrlio = ape_rmse(result_of(results(), fusion::Method::kAfrlio).frames);
  EXPECT_LE(afrlio, 1.05 * lio);
}

TEST(ClearScene, NoFalseSwitch) {
  const auto& af = result_of(results(), fusion::Method::kAfrlio);
  EXPECT_EQ(af.counters.switches, 0u);
  for (const auto& f : af.frames) EXPECT_EQ(f.mode, fusion::Mode::kLidar) << "at t = " << f.t;
}

TEST(ClearScene, EveryEstimateFinite) {
  for (const auto& r : results()) EXPECT_TRUE(r.all_finite) << method_name(r.method);
}

}  // namespace
}  // namespace afrlio::odometry_test
