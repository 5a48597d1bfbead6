// The final smoothing of the whole trajectory (PoseGraph::smoothed_poses): what the window cannot
// do (correct the poses inside an outage from the fixes after it), what it must not do (move
// anything without fixes), and the fixes' slow error as a Gauss-Markov bias
// (fusion/factors/gps_bias_factors.hpp).
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "fusion/pose_graph.hpp"

namespace afrlio::fusion {
namespace {

// 1 m steps along x; the odometry measures each `step_x` long (truth: 1 m).
struct Drive {
  GraphConfig config;
  double step_x = 1.0;
  double sigma_p = 0.02;  // per step, per axis
  double fix_rate_per_step = 1.0;
};

// Keyframes 0..n-1; fixes at keyframe k when has_fix(k), measuring truth + offset(k), time k (s).
template <typename HasFix, typename Offset>
PoseGraph drive(const Drive& d, int n, HasFix has_fix, Offset offset) {
  PoseGraph graph(d.config);
  graph.add_first_keyframe(Eigen::Isometry3d::Identity());
  graph.set_alignment(Eigen::Isometry3d::Identity());
  const double s2 = d.sigma_p * d.sigma_p;
  const Matrix6d Sigma = Eigen::Matrix<double, 6, 1>(1e-10, 1e-10, 1e-10, s2, s2, s2).asDiagonal();
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  step.translation() = Eigen::Vector3d(d.step_x, 0.0, 0.0);
  for (int k = 1; k < n; ++k) {
    graph.add_keyframe(graph.pose(k - 1) * step, step, Sigma);
    if (has_fix(k)) {
      graph.add_gps_factor(k, Eigen::Vector3d::Zero(),
                           Eigen::Vector3d(double(k), 0.0, 0.0) + offset(k), 0.5, 0.5, 1.0,
                           double(k));
    }
    graph.optimize();
  }
  return graph;
}

double max_error(const std::vector<Eigen::Isometry3d>& poses, int from, int to) {
  double worst = 0.0;
  for (int k = from; k < to; ++k)
    worst = std::max(worst, (poses[k].translation() - Eigen::Vector3d(k, 0.0, 0.0)).norm());
  return worst;
}

// An outage of 300 keyframes with 0.5% too long odometry steps, exact fixes on both sides: the
// window (causal) carries the 1.5 m drift out of the outage; the smoothing brings the middle of
// the outage back, since the fixes after it say where it ended.
TEST(PoseGraphSmoothing, FixesAfterAnOutageCorrectThePosesInsideIt) {
  Drive d;
  d.config.window = 20;
  d.step_x = 1.005;
  d.config.smoothing.gps_correlated_share = 0.0;  // exact fixes: nothing slow to model
  const int before = 60, outage = 300, after = 60;
  auto has_fix = [&](int k) { return k <= before || k > before + outage; };
  auto exact = [](int) { return Eigen::Vector3d::Zero(); };
  const PoseGraph graph = drive(d, before + outage + after, has_fix, exact);
  const std::vector<Eigen::Isometry3d> window = graph.poses();
  GraphSolveSummary summary;
  const std::vector<Eigen::Isometry3d> smoothed = graph.smoothed_poses(&summary);
  ASSERT_EQ(smoothed.size(), window.size());
  const int mid = before + outage / 2;
  const double e_window = (window[mid].translation() - Eigen::Vector3d(mid, 0, 0)).norm();
  const double e_smoothed = (smoothed[mid].translation() - Eigen::Vector3d(mid, 0, 0)).norm();
  std::printf("[smoothing] mid-outage error: window %.3f m, smoothed %.3f m (%d iterations)\n",
              e_window, e_smoothed, summary.iterations);
  EXPECT_GT(e_window, 0.6);                // 150 steps x 5 mm
  EXPECT_LT(e_smoothed, 0.25 * e_window);  // the drift is spread back over the outage
  const int n = before + outage + after;
  EXPECT_LE(max_error(smoothed, before + outage + 1, n), max_error(window, before + outage + 1, n));
  EXPECT_EQ(summary.free_keyframes, graph.size() - 1);
  // The window itself is untouched by the smoothing.
  for (int k = 0; k < graph.size(); ++k)
    EXPECT_LT((graph.pose(k).translation() - window[k].translation()).norm(), 1e-12);
}

// Without a single fix the smoothing has only the between-factors, which the chain already
// satisfies: nothing moves.
TEST(PoseGraphSmoothing, WithoutFixesNothingMoves) {
  Drive d;
  d.step_x = 1.01;
  const PoseGraph graph = drive(d, 200, [](int) { return false; },
                                [](int) { return Eigen::Vector3d::Zero(); });
  const std::vector<Eigen::Isometry3d> window = graph.poses(), smoothed = graph.smoothed_poses();
  for (std::size_t k = 0; k < window.size(); ++k)
    EXPECT_LT((smoothed[k].translation() - window[k].translation()).norm(), 1e-9) << k;
}

// 30 fixes after an outage that all share one 1 m error upwards (the atmosphere's slow delay
// after an outage), odometry good to 0.14 m over the outage: taken as white, the 30 fixes pin the
// end of the trajectory to their mean, most of the way up; with the slow part as a Gauss-Markov
// bias they count as about one look at it, and the end stays near the odometry.
TEST(PoseGraphSmoothing, ASharedSlowErrorIsNotAveragedAway) {
  auto end_error = [](double share) {
    Drive d;
    d.config.window = 20;
    d.sigma_p = 0.01;
    d.config.smoothing.gps_correlated_share = share;
    const int before = 100, outage = 200, after = 30;
    auto has_fix = [&](int k) { return k <= before || k > before + outage; };
    auto offset = [&](int k) {
      return k > before ? Eigen::Vector3d(0.0, 0.0, 1.0) : Eigen::Vector3d::Zero();
    };
    const PoseGraph graph = drive(d, before + outage + after, has_fix, offset);
    const auto smoothed = graph.smoothed_poses();
    const int last = graph.size() - 1;
    return (smoothed[last].translation() - Eigen::Vector3d(last, 0.0, 0.0)).norm();
  };
  const double white = end_error(0.0), slow = end_error(0.8);
  std::printf("[smoothing] end error under a shared 1 m error: white %.3f m, Gauss-Markov %.3f m\n",
              white, slow);
  EXPECT_GT(white, 0.5);
  EXPECT_LT(slow, 0.3 * white);
}

TEST(PoseGraphSmoothing, RejectsABadConfiguration) {
  BackendConfig c;
  c.graph.smoothing.gps_correlated_share = 1.0;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c.graph.smoothing.gps_correlated_share = 0.8;
  c.graph.smoothing.gps_correlation_time_s = 0.0;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c.graph.smoothing.gps_correlation_time_s = 30.0;
  c.graph.smoothing.max_iterations = 0;
  EXPECT_THROW(validate(c), std::invalid_argument);
}

}  // namespace
}  // namespace afrlio::fusion
