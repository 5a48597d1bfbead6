// The precipitation filter on simulated scans of scenarios/snowy_campus.yaml (the first 5 s of
// its loop), scored against the simulator's labels (the filter sees x, y, z, intensity, ring and
// time only). Measured on the first 20 s (tests/fusion_precip/precip_probe scan):
//   rate mm/h   flakes   recall   precision   surface removed
//   0 (clear)   0        -        -           0.003%
//   0.1         7.8%     0.9997   0.9997      0.002%
//   0.5         25%      0.9977   0.9999      0.004%
//   1.0         36%      0.9925   0.9992      0.043%
// The gates sit a little below.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "snow_score.hpp"
#include "tools/scenario/loader.hpp"

namespace afrlio::precip_test {
namespace {

SnowScore score(double rate_mm_h) {
  const tools::Scenario sc = tools::load_scenario(std::string(AFRLIO_SOURCE_DIR) + "/scenarios/snowy_campus.yaml");
  SnowScene s{sc.world, sc.trajectory, sc.sensors, sc.seed, 5.0};
  if (rate_mm_h > 0.0) s.world.precipitation.rate_mm_h = rate_mm_h;
  else s.world.precipitation = sim::PrecipitationConfig{};
  const SnowScore out = score_filter(s, fusion::PrecipitationFilterConfig{});
  std::printf("%.1f mm/h: %zu scans, flakes %.1f%%, recall %.4f, precision %.4f, surface removed %.4f%%\n", rate_mm_h,
              out.scans, 100.0 * out.flake_share(), out.recall(), out.precision(), 100.0 * out.surface_removed_share());
  return out;
}

TEST(SnowScans, ClearWeatherLosesAlmostNothing) {
  const SnowScore s = score(0.0);
  ASSERT_GT(s.scans, 40u);
  EXPECT_EQ(s.flakes, 0u);
  EXPECT_LT(s.surface_removed_share(), 1e-4);
}

TEST(SnowScans, LightSnowFlakesRemovedSurfacesKept) {
  const SnowScore s = score(0.1);
  ASSERT_GT(s.flakes, 10000u);
  EXPECT_GE(s.recall(), 0.99);
  EXPECT_GE(s.precision(), 0.995);
  EXPECT_LT(s.surface_removed_share(), 2e-4);
}

TEST(SnowScans, ModerateSnowFlakesRemovedSurfacesKept) {
  const SnowScore s = score(0.5);
  EXPECT_GT(s.flake_share(), 0.15);
  EXPECT_GE(s.recall(), 0.99);
  EXPECT_GE(s.precision(), 0.995);
  EXPECT_LT(s.surface_removed_share(), 2e-4);
}

TEST(SnowScans, OneMillimetrePerHourStillAbove98Percent) {
  const SnowScore s = score(1.0);
  EXPECT_GE(s.recall(), 0.98);
  EXPECT_GE(s.precision(), 0.99);
  EXPECT_LT(s.surface_removed_share(), 1e-3);
}

}  // namespace
}  // namespace afrlio::precip_test
