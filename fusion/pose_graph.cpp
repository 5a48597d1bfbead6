#include "fusion/pose_graph.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "fusion/detail/pose_graph_impl.hpp"
#include "fusion/factors/between_factor.hpp"
#include "fusion/factors/gps_enu_factor.hpp"

namespace afrlio::fusion {

using pose_graph_detail::GpsRecord;
using pose_graph_detail::PoseBlock;

Eigen::MatrixXd sqrt_information(const Eigen::MatrixXd& Sigma, const char* what) {
  const double scale = 1.0 + Sigma.cwiseAbs().maxCoeff();
  if (Sigma.rows() != Sigma.cols() || !Sigma.allFinite() ||
      (Sigma - Sigma.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    throw std::invalid_argument(std::string(what) + " is not a finite symmetric matrix.");
  }
  const Eigen::LLT<Eigen::MatrixXd> llt_sigma(Sigma);
  if (llt_sigma.info() != Eigen::Success) {
    throw std::invalid_argument(std::string(what) + " is not positive definite.");
  }
  const Eigen::MatrixXd information =
      llt_sigma.solve(Eigen::MatrixXd::Identity(Sigma.rows(), Sigma.cols()));
  const Eigen::LLT<Eigen::MatrixXd> llt_info(0.5 * (information + information.transpose()));
  if (llt_info.info() != Eigen::Success) {
    throw std::invalid_argument(std::string(what) + " is too ill-conditioned to invert.");
  }
  return llt_info.matrixU();
}

PoseGraph::PoseGraph(const GraphConfig& config) : impl_(std::make_unique<Impl>(config)) {
  if (config.window < 2 || config.max_iterations < 1) {
    throw std::invalid_argument("PoseGraph: window must be >= 2 and max_iterations >= 1, got " +
                                std::to_string(config.window) + " and " +
                                std::to_string(config.max_iterations) + ".");
  }
}
PoseGraph::~PoseGraph() = default;
PoseGraph::PoseGraph(PoseGraph&&) noexcept = default;
PoseGraph& PoseGraph::operator=(PoseGraph&&) noexcept = default;

int PoseGraph::add_first_keyframe(const Eigen::Isometry3d& T_world_body) {
  if (!impl_->blocks.empty()) {
    throw std::invalid_argument("PoseGraph::add_first_keyframe: the graph already has keyframes.");
  }
  if (!T_world_body.matrix().allFinite()) {
    throw std::invalid_argument("PoseGraph::add_first_keyframe: the pose is not finite.");
  }
  PoseBlock& b = impl_->blocks.emplace_back();
  impl_->gps.emplace_back();
  impl_->residuals.emplace_back();
  impl_->increments.emplace_back();
  b.set(T_world_body);
  impl_->anchor_mean = b.get();
  impl_->add_blocks(b);
  // The gauge: the first pose is the origin of the graph's world frame.
  impl_->problem->SetParameterBlockConstant(b.q);
  impl_->problem->SetParameterBlockConstant(b.t);
  impl_->first_free = 1;
  return 0;
}

int PoseGraph::add_keyframe(const Eigen::Isometry3d& T_world_body_initial,
                            const Eigen::Isometry3d& T_prev_cur, const Matrix6d& Sigma_prev_cur) {
  if (impl_->blocks.empty()) {
    throw std::invalid_argument("PoseGraph::add_keyframe: call add_first_keyframe first.");
  }
  if (!T_world_body_initial.matrix().allFinite() || !T_prev_cur.matrix().allFinite()) {
    throw std::invalid_argument("PoseGraph::add_keyframe: a pose is not finite.");
  }
  const Matrix6d U = sqrt_information(Sigma_prev_cur, "PoseGraph between-factor covariance");
  PoseBlock& prev = impl_->blocks.back();
  PoseBlock& cur = impl_->blocks.emplace_back();
  impl_->gps.emplace_back();
  impl_->residuals.emplace_back();
  impl_->increments.push_back({T_prev_cur, 0.5 * (Sigma_prev_cur + Sigma_prev_cur.transpose())});
  cur.set(T_world_body_initial);
  impl_->add_blocks(cur);
  const ceres::ResidualBlockId between = impl_->problem->AddResidualBlock(
      factors::BetweenFactor::Create(Eigen::Quaterniond(T_prev_cur.linear()),
                                     T_prev_cur.translation(), U),
      nullptr, prev.q, prev.t, cur.q, cur.t);
  impl_->residuals[impl_->residuals.size() - 2].push_back(between);
  impl_->slide();
  return static_cast<int>(impl_->blocks.size()) - 1;
}

void PoseGraph::set_alignment(const Eigen::Isometry3d& T_enu_world_initial) {
  if (impl_->has_alignment) {
    throw std::invalid_argument("PoseGraph::set_alignment: the alignment is already set.");
  }
  if (!T_enu_world_initial.matrix().allFinite()) {
    throw std::invalid_argument("PoseGraph::set_alignment: the pose is not finite.");
  }
  const Eigen::Matrix3d& R = T_enu_world_initial.linear();
  impl_->alignment[0] = std::atan2(R(1, 0), R(0, 0));
  for (int i = 0; i < 3; ++i) impl_->alignment[i + 1] = T_enu_world_initial.translation()(i);
  impl_->problem->AddParameterBlock(impl_->alignment, 4);
  impl_->has_alignment = true;
}

bool PoseGraph::has_alignment() const {
  return impl_->has_alignment;
}

Eigen::Isometry3d PoseGraph::T_enu_world() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (!impl_->has_alignment) return T;
  T.linear() = Eigen::AngleAxisd(impl_->alignment[0], Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(impl_->alignment[1], impl_->alignment[2], impl_->alignment[3]);
  return T;
}

void PoseGraph::add_gps_factor(int k, const Eigen::Vector3d& p_k_point,
                               const Eigen::Vector3d& p_enu, double sigma_h, double sigma_v,
                               double weight, double t_fix) {
  const std::string at = "PoseGraph::add_gps_factor (keyframe " + std::to_string(k) + "): ";
  if (!impl_->has_alignment) throw std::invalid_argument(at + "call set_alignment first.");
  if (k < 0 || k >= size()) {
    throw std::invalid_argument(at + "no such keyframe (size " + std::to_string(size()) + ").");
  }
  if (!(weight > 0.0 && weight <= 1.0)) {
    throw std::invalid_argument(at + "weight must be in (0, 1], got " + std::to_string(weight) +
                                ".");
  }
  if (!(sigma_h > 0.0) || !(sigma_v > 0.0) || !std::isfinite(sigma_h + sigma_v)) {
    throw std::invalid_argument(at + "sigmas must be finite and > 0, got " +
                                std::to_string(sigma_h) + " and " + std::to_string(sigma_v) + ".");
  }
  if (!p_k_point.allFinite() || !p_enu.allFinite()) {
    throw std::invalid_argument(at + "a position is not finite.");
  }
  const GpsRecord g{p_k_point, p_enu, weight / (sigma_h * sigma_h), weight / (sigma_v * sigma_v)};
  impl_->all_gps.push_back({k, t_fix, p_k_point, p_enu, sigma_h, sigma_v, weight});
  const auto i = static_cast<std::size_t>(k);
  PoseBlock& b = impl_->blocks[i];
  if (k < impl_->first_in_problem) {
    impl_->fold(b, g);
    impl_->refresh_folded_block();
    return;
  }
  impl_->residuals[i].push_back(impl_->problem->AddResidualBlock(
      factors::GpsEnuFactor::Create(p_k_point, p_enu, sigma_h, sigma_v, weight), nullptr, b.q, b.t,
      impl_->alignment));
  impl_->gps[i].push_back(g);
}

std::optional<Eigen::Matrix3d> PoseGraph::translation_covariance(int k) const {
  if (!is_free(k)) return std::nullopt;
  Impl& g = *impl_;
  // The Jacobian of every residual of the problem with respect to its variable blocks, both in
  // an order that depends on the graph alone: the keyframes oldest first (each q then t), the
  // alignment last; the residuals by keyframe as they were added, then the anchor's prior and the
  // folded fixes. (ceres::Covariance sorts the blocks by their addresses, which moved the result
  // in its last bits from run to run.) Then Sigma = (J^T J)^-1 restricted to t_k, by a sparse
  // Cholesky factorisation in that order: a chain, so no fill beyond the band and the alignment.
  ceres::Problem::EvaluateOptions options;
  options.num_threads = 1;
  int t_column = -1, columns = 0;
  for (int i = g.first_in_problem; i < size(); ++i) {
    // Also those of a constant keyframe (the gauge, a held anchor): its between-factor to the
    // next keyframe and its fixes still constrain the free blocks.
    for (const ceres::ResidualBlockId id : g.residuals[static_cast<std::size_t>(i)]) {
      options.residual_blocks.push_back(id);
    }
    PoseBlock& b = g.blocks[static_cast<std::size_t>(i)];
    if (g.problem->IsParameterBlockConstant(b.q)) continue;
    if (i == k) t_column = columns + 3;
    options.parameter_blocks.push_back(b.q);
    options.parameter_blocks.push_back(b.t);
    columns += 6;
  }
  if (g.has_alignment) {
    std::vector<ceres::ResidualBlockId> on_alignment;
    g.problem->GetResidualBlocksForParameterBlock(g.alignment, &on_alignment);
    if (!on_alignment.empty()) options.parameter_blocks.push_back(g.alignment);
  }
  if (g.anchor_prior) options.residual_blocks.push_back(g.anchor_prior);
  if (g.folded_block) options.residual_blocks.push_back(g.folded_block);
  if (t_column < 0) return std::nullopt;
  ceres::CRSMatrix J;
  if (!g.problem->Evaluate(options, nullptr, nullptr, nullptr, &J)) return std::nullopt;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(J.values.size());
  for (int r = 0; r < J.num_rows; ++r) {
    for (int e = J.rows[static_cast<std::size_t>(r)]; e < J.rows[static_cast<std::size_t>(r) + 1]; ++e) {
      entries.emplace_back(r, J.cols[static_cast<std::size_t>(e)], J.values[static_cast<std::size_t>(e)]);
    }
  }
  Eigen::SparseMatrix<double> Js(J.num_rows, J.num_cols);
  Js.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SparseMatrix<double> H = Js.transpose() * Js;
  const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> llt(H);
  if (llt.info() != Eigen::Success) return std::nullopt;
  // Rank deficient when a pivot of H (the factor's diagonal, squared) is below 1e-14 of the
  // largest: the bound of ceres::Covariance's default min_reciprocal_condition_number.
  const Eigen::SparseMatrix<double> L = llt.matrixL();
  const Eigen::VectorXd pivots = L.diagonal().array().square();
  if (!(pivots.minCoeff() >= 1e-14 * pivots.maxCoeff())) return std::nullopt;
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(J.num_cols, 3);
  for (int j = 0; j < 3; ++j) E(t_column + j, j) = 1.0;
  const Eigen::MatrixXd X = llt.solve(E);
  if (llt.info() != Eigen::Success) return std::nullopt;
  const Eigen::Matrix3d C = X.middleRows(t_column, 3);
  if (!C.allFinite()) return std::nullopt;
  return C;
}

int PoseGraph::folded_gps_fixes() const {
  return impl_->folded.count();
}

GraphSolveSummary PoseGraph::optimize() {
  GraphSolveSummary out;
  out.free_keyframes = size() - impl_->first_free;
  out.residual_blocks = impl_->problem->NumResidualBlocks();
  if (out.free_keyframes <= 0) return out;
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = impl_->config.max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(options, impl_->problem.get(), &summary);
  out.iterations = static_cast<int>(summary.iterations.size());
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  return out;
}

int PoseGraph::size() const {
  return static_cast<int>(impl_->blocks.size());
}

bool PoseGraph::is_free(int k) const {
  return k >= impl_->first_free && k < size();
}

Eigen::Isometry3d PoseGraph::pose(int k) const {
  if (k < 0 || k >= size()) {
    throw std::invalid_argument("PoseGraph::pose: keyframe " + std::to_string(k) +
                                " does not exist (size " + std::to_string(size()) + ").");
  }
  return impl_->blocks[static_cast<std::size_t>(k)].get();
}

std::vector<Eigen::Isometry3d> PoseGraph::poses() const {
  std::vector<Eigen::Isometry3d> out;
  out.reserve(impl_->blocks.size());
  for (const PoseBlock& b : impl_->blocks) out.push_back(b.get());
  return out;
}

}  // namespace afrlio::fusion
