// Gates on a long plain tunnel (GPS off): afrlio APE at most 0.5 x lio; the switch follows the
// simulator's degradation truth (geometry: nothing constrains the motion along the axis).
#include <gtest/gtest.h>

#include "gate_report.hpp"
#include "switching.hpp"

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
  const auto spans = degraded_spans(af.frames);
  ASSERT_FALSE(spans.empty()) << "the simulator reports no sustained degradation";
  for (const auto& s : spans) {
    const auto in = first_in_mode(af.frames, s.onset - 0.5, fusion::Mode::kRadar);
    ASSERT_TRUE(in.has_value());
    const auto back = first_in_mode(af.frames, *in, fusion::Mode::kLidar);
    std::printf("[tunnel] degraded %.1f..%.1f s: radar mode from %.1f s (%+.2f s), LiDAR again at %s\n", s.onset,
                s.recovery, *in, *in - s.onset, back ? std::to_string(*back).c_str() : "never");
    EXPECT_LE(*in - s.onset, 0.5);
    EXPECT_GE(*in - s.onset, -0.5);
    if (s.recovery < af.frames.back().t - 2.0) {
      ASSERT_TRUE(back.has_value());
      EXPECT_LE(*back - s.recovery, 2.0);
      EXPECT_GE(*back - s.recovery, -0.5);
    }
  }
}

TEST(TunnelScene, EveryEstimateFinite) {
  for (const auto& r : results()) EXPECT_TRUE(r.all_finite) << method_name(r.method);
}

}  // namespace
}  // namespace afrlio::odometry_test
