// The pose graph's sliding window: which keyframes stay free, where the fixes of dropped ones go,
// and what the keyframe before the window carries (held constant, or the marginal prior).
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "fusion/pose_graph.hpp"

namespace afrlio::fusion {
namespace {

// An outage with drifting odometry (0.5% too long a step, honest covariance for it), then exact
// fixes: with the anchor held constant the window cannot come back; with the marginalised anchor
// (GraphConfig::marginalise_anchor) it does, and before the outage both follow the fixes alike.
TEST(PoseGraph, MarginalisedAnchorLetsTheFixesPullTheWindowBackAfterAnOutage) {
  auto error_after = [](bool marginalise, int fixes_after) {
    GraphConfig gc;
    gc.window = 20;
    gc.max_iterations = 10;
    gc.marginalise_anchor = marginalise;
    PoseGraph graph(gc);
    graph.add_first_keyframe(Eigen::Isometry3d::Identity());
    graph.set_alignment(Eigen::Isometry3d::Identity());
    // 2 cm per 1 m step (0.35 m over the outage) and almost no rotation noise.
    const Matrix6d Sigma =
        Eigen::Matrix<double, 6, 1>(1e-8, 1e-8, 1e-8, 4e-4, 4e-4, 4e-4).asDiagonal();
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.translation() = Eigen::Vector3d(1.005, 0.0, 0.0);  // measured; the truth moves 1 m
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    const int before = 60, outage = 300;
    for (int k = 1; k <= before + outage + fixes_after; ++k) {
      T = graph.pose(k - 1) * step;
      graph.add_keyframe(T, step, Sigma);
      const bool fix = k <= before || k > before + outage;
      if (fix) {
        graph.add_gps_factor(k, Eigen::Vector3d::Zero(), Eigen::Vector3d(double(k), 0.0, 0.0), 0.5,
                             0.5, 1.0);
      }
      graph.optimize();
    }
    return std::abs(graph.pose(graph.size() - 1).translation().x() - double(graph.size() - 1));
  };
  const double exit_m = error_after(true, 0), exit_c = error_after(false, 0);
  const double after_m = error_after(true, 60), after_c = error_after(false, 60);
  std::printf("[anchor] error at the exit %.3f / %.3f m, 60 fixes later %.3f / %.3f m "
              "(marginalised / constant)\n", exit_m, exit_c, after_m, after_c);
  EXPECT_NEAR(exit_m, exit_c, 0.05);  // both carry the 1.5 m drift through the outage
  EXPECT_GT(exit_m, 1.2);
  EXPECT_GT(after_c, 0.5 * exit_c);  // held constant: most of it still there 60 fixes later
  EXPECT_LT(after_m, 0.4);           // marginalised: back near the fixes (the 0.5% keeps on)
}

TEST(PoseGraph, SlidingWindowKeepsTheNewestKeyframesFree) {
  GraphConfig gc;
  gc.window = 5;
  PoseGraph graph(gc);
  graph.add_first_keyframe(Eigen::Isometry3d::Identity());
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  step.translation() = Eigen::Vector3d(1.0, 0.0, 0.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 1; i < 20; ++i) {
    T = T * step;
    graph.add_keyframe(T, step, Matrix6d::Identity() * 1e-4);
  }
  for (int k = 0; k < 20; ++k) EXPECT_EQ(graph.is_free(k), k >= 15) << k;
  EXPECT_THROW(graph.add_gps_factor(19, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1.0,
                                    1.0, 1.0),
               std::invalid_argument);  // before the alignment
  graph.set_alignment(Eigen::Isometry3d::Identity());
  // A fix of a keyframe that left the problem constrains the alignment alone.
  graph.add_gps_factor(3, Eigen::Vector3d::Zero(), Eigen::Vector3d(3.0, 0.0, 0.0), 1.0, 1.0, 1.0);
  EXPECT_EQ(graph.folded_gps_fixes(), 1);
  const GraphSolveSummary s = graph.optimize();
  EXPECT_EQ(s.free_keyframes, 5);
  EXPECT_EQ(s.residual_blocks, 6);  // the between-factors into the 5 free keyframes + the folded
  EXPECT_THROW(graph.add_gps_factor(19, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1.0,
                                    1.0, 0.0),
               std::invalid_argument);
  EXPECT_THROW(graph.add_gps_factor(20, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1.0,
                                    1.0, 1.0),
               std::invalid_argument);
  EXPECT_THROW(graph.pose(20), std::invalid_argument);
}

}  // namespace
}  // namespace afrlio::fusion
