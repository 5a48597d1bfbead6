#include "fusion/pose_graph.hpp"

#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>
#include <vector>

#include <ceres/ceres.h>

#include <Eigen/Cholesky>

#include "fusion/alignment_statistics.hpp"
#include "fusion/factors/alignment_prior_factor.hpp"
#include "fusion/factors/between_factor.hpp"
#include "fusion/factors/gps_enu_factor.hpp"

namespace afrlio::fusion {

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

namespace {

struct PoseBlock {
  double q[4] = {0.0, 0.0, 0.0, 1.0};  // x y z w (Eigen storage order)
  double t[3] = {0.0, 0.0, 0.0};

  void set(const Eigen::Isometry3d& T) {
    Eigen::Map<Eigen::Quaterniond> q_map(q);
    Eigen::Map<Eigen::Vector3d> t_map(t);
    q_map = Eigen::Quaterniond(T.linear()).normalized();
    t_map = T.translation();
  }
  Eigen::Isometry3d get() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Map<const Eigen::Quaterniond>(q).normalized().toRotationMatrix();
    T.translation() = Eigen::Map<const Eigen::Vector3d>(t);
    return T;
  }
};

// A fix attached to a keyframe, kept until the keyframe leaves the problem.
struct GpsRecord {
  Eigen::Vector3d p_k_point;
  Eigen::Vector3d p_enu;
  double w_h = 0.0;  // rho / sigma_h^2
  double w_v = 0.0;  // rho / sigma_v^2
};

}  // namespace

struct PoseGraph::Impl {
  GraphConfig config;
  // Shared by every quaternion block; declared before the problem so that it outlives it.
  std::unique_ptr<ceres::Manifold> quaternion_manifold;
  std::unique_ptr<ceres::Problem> problem;
  // A deque keeps element addresses stable: Ceres holds pointers into the blocks.
  std::deque<PoseBlock> blocks;
  std::deque<std::vector<GpsRecord>> gps;  // per keyframe, while it is in the problem
  // The alignment [psi, t_x, t_y, t_z] and the fixes of keyframes that left the problem.
  bool has_alignment = false;
  double alignment[4] = {0.0, 0.0, 0.0, 0.0};
  AlignmentStatistics folded;
  ceres::ResidualBlockId folded_block = nullptr;
  int first_free = 0;        // keyframes [first_free, size) are free
  int first_in_problem = 0;  // keyframes [first_in_problem, size) are in the problem
  explicit Impl(const GraphConfig& c) : config(c) {
    ceres::Problem::Options options;
    options.enable_fast_removal = true;  // blocks leave the window at every keyframe
    options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    quaternion_manifold = std::make_unique<ceres::EigenQuaternionManifold>();
    problem = std::make_unique<ceres::Problem>(options);
  }

  void add_blocks(PoseBlock& b) {
    problem->AddParameterBlock(b.q, 4, quaternion_manifold.get());
    problem->AddParameterBlock(b.t, 3);
  }

  // A fix of a keyframe outside the problem: its (now fixed) pose maps the antenna to world.
  void fold(const PoseBlock& b, const GpsRecord& g) {
    folded.add(b.get() * g.p_k_point, g.p_enu, g.w_h, g.w_v);
  }
  void refresh_folded_block() {
    if (folded.empty()) return;
    if (folded_block) problem->RemoveResidualBlock(folded_block);
    folded_block = problem->AddResidualBlock(factors::AlignmentPriorFactor::Create(folded),
                                             nullptr, alignment);
  }

  // Slide the window: keep `window` free keyframes, one constant keyframe before them.
  void slide() {
    const int n = static_cast<int>(blocks.size());
    while (n - first_free > config.window) {
      PoseBlock& b = blocks[static_cast<std::size_t>(first_free)];
      problem->SetParameterBlockConstant(b.q);
      problem->SetParameterBlockConstant(b.t);
      ++first_free;
    }
    bool folded_any = false;
    while (first_in_problem < first_free - 1) {
      const auto i = static_cast<std::size_t>(first_in_problem);
      PoseBlock& b = blocks[i];
      // Its GPS factors now constrain only the alignment: into the exact folded factor.
      for (const GpsRecord& g : gps[i]) fold(b, g);
      folded_any = folded_any || !gps[i].empty();
      gps[i].clear();
      gps[i].shrink_to_fit();
      problem->RemoveParameterBlock(b.q);  // also removes the residual blocks that use it
      problem->RemoveParameterBlock(b.t);
      ++first_in_problem;
    }
    if (folded_any) refresh_folded_block();
  }
};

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
  b.set(T_world_body);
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
  cur.set(T_world_body_initial);
  impl_->add_blocks(cur);
  impl_->problem->AddResidualBlock(
      factors::BetweenFactor::Create(Eigen::Quaterniond(T_prev_cur.linear()),
                                     T_prev_cur.translation(), U),
      nullptr, prev.q, prev.t, cur.q, cur.t);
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
                               double weight) {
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
  const auto i = static_cast<std::size_t>(k);
  PoseBlock& b = impl_->blocks[i];
  if (k < impl_->first_in_problem) {
    impl_->fold(b, g);
    impl_->refresh_folded_block();
    return;
  }
  impl_->problem->AddResidualBlock(
      factors::GpsEnuFactor::Create(p_k_point, p_enu, sigma_h, sigma_v, weight), nullptr, b.q, b.t,
      impl_->alignment);
  impl_->gps[i].push_back(g);
}

std::optional<Eigen::Matrix3d> PoseGraph::translation_covariance(int k) const {
  if (!is_free(k)) return std::nullopt;
  ceres::Covariance::Options options;
  options.num_threads = 1;
  ceres::Covariance covariance(options);
  double* t = impl_->blocks[static_cast<std::size_t>(k)].t;
  const std::vector<std::pair<const double*, const double*>> pairs = {{t, t}};
  if (!covariance.Compute(pairs, impl_->problem.get())) return std::nullopt;
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> C;
  if (!covariance.GetCovarianceBlock(t, t, C.data())) return std::nullopt;
  if (!C.allFinite()) return std::nullopt;
  return Eigen::Matrix3d(C);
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
