// PoseGraph::translation_covariance: the marginal covariance the GPS test uses for a fused
// reference (fusion/pose_graph_backend.cpp), against the first-order propagation along a chain,
// and the same to the last bit however the graph's blocks lie in memory.
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "fusion/pose_graph.hpp"
#include "fusion/state.hpp"

namespace afrlio::fusion {
namespace {

// From the gauge through two steps of L along x, no fixes: t_1 carries the first step's
// translation noise; t_2 both steps' and keyframe 1's heading error over the lever arm L:
//   C_1 = S_p,   C_2 = 2 S_p + [p]x S_theta [p]x^T,   p = (L, 0, 0).
TEST(PoseGraphCovariance, MatchesThePropagationAlongAChain) {
  const double L = 2.0;
  const Eigen::Matrix<double, 6, 1> d(1e-4, 2e-4, 3e-4, 0.01, 0.04, 0.09);
  const Matrix6d Sigma = d.asDiagonal();
  GraphConfig gc;
  gc.window = 10;
  PoseGraph graph(gc);
  graph.add_first_keyframe(Eigen::Isometry3d::Identity());
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  step.translation() = Eigen::Vector3d(L, 0.0, 0.0);
  graph.add_keyframe(step, step, Sigma);
  graph.add_keyframe(step * step, step, Sigma);
  EXPECT_FALSE(graph.translation_covariance(0));  // the gauge is not free
  const auto C1 = graph.translation_covariance(1);
  const auto C2 = graph.translation_covariance(2);
  ASSERT_TRUE(C1 && C2);
  const Eigen::Matrix3d S_p = d.tail<3>().asDiagonal(), S_theta = d.head<3>().asDiagonal();
  const Eigen::Vector3d p(L, 0.0, 0.0);
  const Eigen::Matrix3d C2_expected = 2.0 * S_p + so3::hat(p) * S_theta * so3::hat(p).transpose();
  EXPECT_LT((*C1 - S_p).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((*C2 - C2_expected).cwiseAbs().maxCoeff(), 1e-12) << *C2;
}

// A window that slides over fixes (the alignment in the problem, keyframes leaving it), built
// three times with the heap laid out differently between the steps: every pose, covariance and
// smoothed pose must agree bit for bit. (ceres::Covariance orders its columns by the blocks' addresses, and Ceres
// removes a leaving block's residuals in the order of a pointer-keyed hash set; both moved the
// results in their last bits with the addresses, e.g. with the length of `afrlio run --out`.)
TEST(PoseGraphCovariance, DoesNotDependOnWhereTheBlocksLie) {
  struct Result {
    std::vector<Eigen::Matrix3d> covariances;
    std::vector<Eigen::Matrix4d> poses, smoothed;
    int available = 0;
  };
  auto build = [](int spacing) {
    std::vector<std::unique_ptr<char[]>> junk;  // kept, and some freed again: holes and offsets
    GraphConfig gc;
    gc.window = 8;
    gc.marginalise_anchor = true;
    auto graph = std::make_unique<PoseGraph>(gc);
    graph->add_first_keyframe(Eigen::Isometry3d::Identity());
    graph->set_alignment(Eigen::Isometry3d::Identity());
    const Matrix6d Sigma = Eigen::Matrix<double, 6, 1>(1e-6, 1e-6, 4e-6, 1e-4, 1e-4, 1e-4).asDiagonal();
    Result r;
    for (int k = 1; k <= 40; ++k) {
      junk.emplace_back(new char[static_cast<std::size_t>(16 + (k * spacing) % 700)]);
      if (k % 3 == 0) junk[static_cast<std::size_t>(k / 2)].reset();
      Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
      step.linear() = Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      step.translation() = Eigen::Vector3d(1.0, 0.01 * (k % 5), 0.0);
      graph->add_keyframe(graph->pose(k - 1) * step, step, Sigma);
      const Eigen::Vector3d fix = graph->pose(k).translation() + Eigen::Vector3d(0.1 * (k % 3), -0.05 * (k % 4), 0.02);
      graph->add_gps_factor(k, Eigen::Vector3d(0.0, 0.0, 1.0), fix, 0.5, 0.8, k % 4 == 0 ? 0.3 : 1.0,
                            0.1 * k);
      graph->optimize();
      // None while the alignment is not yet determined by the fixes (rank deficient).
      const auto C = graph->translation_covariance(k);
      r.available += C ? 1 : 0;
      r.covariances.push_back(C ? *C : Eigen::Matrix3d::Zero());
      r.poses.push_back(graph->pose(k).matrix());
    }
    // The final smoothing builds a problem of its own over every keyframe and fix.
    GraphSolveSummary summary;
    for (const Eigen::Isometry3d& T : graph->smoothed_poses(&summary)) r.smoothed.push_back(T.matrix());
    EXPECT_GT(summary.iterations, 1);  // it solved, rather than handing back the window's poses
    EXPECT_LT(summary.final_cost, summary.initial_cost);
    return r;
  };
  const Result a = build(37), b = build(211), c = build(5);
  std::printf("[covariance] available at %d of %zu keyframes\n", a.available, a.poses.size());
  EXPECT_GE(a.available, 35);
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (std::size_t k = 0; k < a.poses.size(); ++k) {
    EXPECT_TRUE(a.covariances[k] == b.covariances[k] && a.covariances[k] == c.covariances[k]) << k;
    EXPECT_TRUE(a.poses[k] == b.poses[k] && a.poses[k] == c.poses[k]) << k;
  }
  ASSERT_EQ(a.smoothed.size(), 41u);
  ASSERT_EQ(b.smoothed.size(), a.smoothed.size());
  ASSERT_EQ(c.smoothed.size(), a.smoothed.size());
  for (std::size_t k = 0; k < a.smoothed.size(); ++k) {
    EXPECT_TRUE(a.smoothed[k] == b.smoothed[k] && a.smoothed[k] == c.smoothed[k]) << k;
  }
}

}  // namespace
}  // namespace afrlio::fusion
