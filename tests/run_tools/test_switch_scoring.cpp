// metrics.json `degradation` from the simulator's degraded intervals and the mode switches
// (tools/run/switch_scoring.hpp).
#include <gtest/gtest.h>

#include "tools/run/switch_scoring.hpp"

namespace afrlio::tools {
namespace {

TEST(SwitchScoring, DelaysOfOneInterval) {
  const SwitchScore s = score_switches({{10.0, 20.0}}, {{10.3, true}, {21.5, false}});
  ASSERT_EQ(s.detection.size(), 1u);
  EXPECT_NEAR(s.detection[0], 0.3, 1e-12);
  ASSERT_EQ(s.recovery.size(), 1u);
  EXPECT_NEAR(s.recovery[0], 1.5, 1e-12);
  EXPECT_EQ(s.false_switches, 0);
}

TEST(SwitchScoring, AnEarlySwitchCountsAsZeroDelayAndAStrayOneAsFalse) {
  const SwitchScore s =
      score_switches({{10.0, 20.0}}, {{9.5, true}, {21.0, false}, {40.0, true}, {41.0, false}});
  ASSERT_EQ(s.detection.size(), 1u);
  EXPECT_EQ(s.detection[0], 0.0);
  EXPECT_EQ(s.false_switches, 1);
  ASSERT_EQ(s.recovery.size(), 1u);
  EXPECT_NEAR(s.recovery[0], 1.0, 1e-12);
}

// tunnel_gnss: one-frame intervals just before the tunnel, the system in radar mode from 17.9 s
// through the tunnel, back at 57.4 s after the last interval ended at 56.2 s: one recovery of
// 1.2 s, not 39.4 s for the blip at 18.0 s.
TEST(SwitchScoring, RecoveryBelongsToTheLastIntervalTheSystemStayedThrough) {
  const SwitchScore s = score_switches({{18.0, 18.0}, {18.7, 18.7}, {20.6, 53.1}, {54.3, 56.2}},
                                       {{17.9, true}, {57.4, false}});
  ASSERT_EQ(s.recovery.size(), 1u);
  EXPECT_NEAR(s.recovery[0], 1.2, 1e-9);
  EXPECT_EQ(s.false_switches, 0);
  // Detection: the switch at 17.9 s answers the intervals within 1 s of it.
  EXPECT_EQ(s.detection.size(), 2u);
}

TEST(SwitchScoring, NoSwitchBackNoRecovery) {
  const SwitchScore s = score_switches({{5.0, 8.0}}, {{5.2, true}});
  EXPECT_TRUE(s.recovery.empty());
  EXPECT_EQ(s.detection.size(), 1u);
}

}  // namespace
}  // namespace afrlio::tools
