// PoseGraph::smoothed_poses: the whole trajectory solved once more after a run (pose_graph.hpp).
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <ceres/ceres.h>

#include "fusion/detail/pose_graph_impl.hpp"
#include "fusion/factors/between_factor.hpp"
#include "fusion/factors/gps_bias_factors.hpp"
#include "fusion/factors/gps_enu_factor.hpp"
#include "fusion/pose_graph.hpp"

namespace afrlio::fusion {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace

std::vector<Eigen::Isometry3d> PoseGraph::smoothed_poses(GraphSolveSummary* summary) const {
  const Impl& g = *impl_;
  using pose_graph_detail::GpsFactorRecord;
  using pose_graph_detail::PoseBlock;
  const SmoothingConfig& sc = g.config.smoothing;
  std::vector<Eigen::Isometry3d> current = poses();
  if (summary) *summary = GraphSolveSummary{};
  if (current.size() < 2) return current;
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::EigenQuaternionManifold manifold;
  std::vector<PoseBlock> blocks(current.size());
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    blocks[k].set(current[k]);
    problem.AddParameterBlock(blocks[k].q, 4, &manifold);
    problem.AddParameterBlock(blocks[k].t, 3);
  }
  problem.SetParameterBlockConstant(blocks[0].q);  // the gauge, as in the window
  problem.SetParameterBlockConstant(blocks[0].t);
  for (std::size_t k = 1; k < blocks.size(); ++k) {
    const Impl::Increment& inc = g.increments[k];
    problem.AddResidualBlock(
        factors::BetweenFactor::Create(Eigen::Quaterniond(inc.T_prev_cur.linear()),
                                       inc.T_prev_cur.translation(),
                                       sqrt_information(inc.Sigma, "PoseGraph between-factor")),
        nullptr, blocks[k - 1].q, blocks[k - 1].t, blocks[k].q, blocks[k].t);
  }
  double alignment[4] = {g.alignment[0], g.alignment[1], g.alignment[2], g.alignment[3]};
  // One bias per fix (fusion/factors/gps_bias_factors.hpp), in the order the fixes came.
  std::vector<std::array<double, 3>> biases(g.all_gps.size(), {0.0, 0.0, 0.0});
  if (g.has_alignment && !g.all_gps.empty()) {
    problem.AddParameterBlock(alignment, 4);
    const double share = sc.gps_correlated_share, white = 1.0 - share;
    for (std::size_t j = 0; j < g.all_gps.size(); ++j) {
      const GpsFactorRecord& r = g.all_gps[j];
      PoseBlock& b = blocks[static_cast<std::size_t>(r.keyframe)];
      if (share <= 0.0) {
        problem.AddResidualBlock(
            factors::GpsEnuFactor::Create(r.p_k_point, r.p_enu, r.sigma_h, r.sigma_v, r.weight),
            nullptr, b.q, b.t, alignment);
        continue;
      }
      const double s_bh = r.sigma_h * std::sqrt(share), s_bv = r.sigma_v * std::sqrt(share);
      problem.AddResidualBlock(
          factors::GpsBiasedEnuFactor::Create(r.p_k_point, r.p_enu, r.sigma_h * std::sqrt(white),
                                              r.sigma_v * std::sqrt(white), r.weight),
          nullptr, b.q, b.t, alignment, biases[j].data());
      const double dt = j > 0 ? r.t - g.all_gps[j - 1].t : kInfinity;
      const double phi = std::isfinite(dt) && dt >= 0.0 ? std::exp(-dt / sc.gps_correlation_time_s)
                                                         : 0.0;
      if (j == 0 || phi < 1e-6) {
        problem.AddResidualBlock(
            factors::BiasPriorFactor::Create(Eigen::Vector3d(1.0 / s_bh, 1.0 / s_bh, 1.0 / s_bv)),
            nullptr, biases[j].data());
      } else {
        const double d = std::sqrt(1.0 - phi * phi);
        problem.AddResidualBlock(
            factors::GaussMarkovFactor::Create(
                phi, Eigen::Vector3d(1.0 / (s_bh * d), 1.0 / (s_bh * d), 1.0 / (s_bv * d))),
            nullptr, biases[j - 1].data(), biases[j].data());
      }
    }
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = sc.max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary s;
  ceres::Solve(options, &problem, &s);
  if (summary) {
    summary->iterations = static_cast<int>(s.iterations.size());
    summary->initial_cost = s.initial_cost;
    summary->final_cost = s.final_cost;
    summary->free_keyframes = static_cast<int>(blocks.size()) - 1;
    summary->residual_blocks = problem.NumResidualBlocks();
  }
  if (!s.IsSolutionUsable() || !(s.final_cost <= s.initial_cost)) return current;
  std::vector<Eigen::Isometry3d> out;
  out.reserve(blocks.size());
  for (const PoseBlock& b : blocks) {
    out.push_back(b.get());
    if (!out.back().matrix().allFinite()) return current;
  }
  return out;
}


}  // namespace afrlio::fusion
