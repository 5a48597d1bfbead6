#include "fusion/pose_graph.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <deque>
#include <stdexcept>
#include <string>
#include <vector>

#include <ceres/ceres.h>

#include <Eigen/Cholesky>

#include "fusion/alignment_statistics.hpp"
#include "fusion/factors/alignment_prior_factor.hpp"
#include "fusion/factors/between_factor.hpp"
#include "fusion/factors/gps_bias_factors.hpp"
#include "fusion/factors/gps_enu_factor.hpp"
#include "fusion/factors/pose_prior_factor.hpp"
#include "fusion/pose_graph_frames.hpp"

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

constexpr double kInfinity = std::numeric_limits<double>::infinity();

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

// A fix as it entered the graph, kept for the whole run (smoothed_poses).
struct GpsFactorRecord {
  int keyframe = 0;
  double t = 0.0;
  Eigen::Vector3d p_k_point;
  Eigen::Vector3d p_enu;
  double sigma_h = 1.0, sigma_v = 1.0, weight = 1.0;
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
  // Per keyframe k > 0: the measured increment from k - 1 and its covariance (the anchor's chain).
  struct Increment {
    Eigen::Isometry3d T_prev_cur = Eigen::Isometry3d::Identity();
    Matrix6d Sigma = Matrix6d::Zero();
  };
  std::deque<Increment> increments;
  std::vector<GpsFactorRecord> all_gps;  // every fix that entered the graph, in order
  // The anchor (keyframe first_free - 1): its prior's mean and covariance (the gauge keyframe 0
  // with zero covariance, held constant instead of carrying a prior).
  ceres::ResidualBlockId anchor_prior = nullptr;
  Eigen::Isometry3d anchor_mean = Eigen::Isometry3d::Identity();
  Matrix6d anchor_sigma = Matrix6d::Zero();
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

  // The anchor's recursion when the window slides by one: the old anchor a = k - 1 leaves, and
  // what it carried (its prior N(T_a, Sigma_a), its own GPS fixes, the between-factor to k) is
  // marginalised into a prior on k, an extended Kalman filter step along the chain of dropped
  // keyframes (right perturbations xi = [dtheta; dp], the alignment taken as known):
  //   update    r_i = R_z(psi) (R_a p_i + t_a) + t - z_i,  H_i = R_z(psi) R_a [-[p_i]x, I],
  //             Lambda = Sigma_a^-1 + sum_i H_i^T W_i H_i,  xi = -Lambda^-1 sum_i H_i^T W_i r_i,
  //             T_a+ = T_a Exp(xi),  Sigma_a+ = Lambda^-1;
  //   predict   T_k = T_a+ T_ak (the measured increment),
  //             Sigma_k = Ad(T_ak^-1) Sigma_a+ Ad(T_ak^-1)^T + Sigma_ak (compose_increment_covariance).
  // The prior's mean is the chain's own estimate, not the window's current one, so the fixes still
  // in the window are not counted twice. Keyframe k then carries N(T_k, Sigma_k) instead of being
  // held constant: after a long outage the window is as uncertain as the odometry made it and the
  // fixes after it pull the whole window back. (The old anchor's fixes also go into the folded
  // alignment factor: counted once for the alignment and once for the chain, a small
  // overconfidence next to the hundreds of fixes the alignment holds.)
  void promote_anchor(int k) {
    const auto a = static_cast<std::size_t>(k - 1);
    PoseBlock& b = blocks[static_cast<std::size_t>(k)];
    Eigen::Isometry3d T_a = anchor_mean;
    Matrix6d Sigma_a = anchor_sigma;
    if (a > 0 && has_alignment && !gps[a].empty()) {
      const Eigen::Matrix3d R_enu_world =
          Eigen::AngleAxisd(alignment[0], Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Eigen::Vector3d t_enu_world(alignment[1], alignment[2], alignment[3]);
      Matrix6d information = Sigma_a.inverse();
      Eigen::Matrix<double, 6, 1> gradient = Eigen::Matrix<double, 6, 1>::Zero();
      for (const GpsRecord& g : gps[a]) {
        const Eigen::Vector3d r = R_enu_world * (T_a * g.p_k_point) + t_enu_world - g.p_enu;
        Eigen::Matrix<double, 3, 6> H;
        H.leftCols<3>() = -R_enu_world * T_a.linear() * skew(g.p_k_point);
        H.rightCols<3>() = R_enu_world * T_a.linear();
        const Eigen::Vector3d w(g.w_h, g.w_h, g.w_v);
        information += H.transpose() * w.asDiagonal() * H;
        gradient += H.transpose() * w.asDiagonal() * r;
      }
      const Eigen::LDLT<Matrix6d> ldlt(0.5 * (information + information.transpose()));
      const Eigen::Matrix<double, 6, 1> xi = -ldlt.solve(gradient);
      Sigma_a = ldlt.solve(Matrix6d::Identity());
      Sigma_a = 0.5 * (Sigma_a + Sigma_a.transpose()).eval();
      Eigen::Isometry3d T_update = Eigen::Isometry3d::Identity();
      const double angle = xi.head<3>().norm();
      if (angle > 0.0) {
        T_update.linear() = Eigen::AngleAxisd(angle, xi.head<3>() / angle).toRotationMatrix();
      }
      T_update.translation() = xi.tail<3>();
      T_a = T_a * T_update;
    }
    const Increment& inc = increments[static_cast<std::size_t>(k)];
    anchor_mean = T_a * inc.T_prev_cur;
    anchor_sigma = compose_increment_covariance(Sigma_a, inc.T_prev_cur, inc.Sigma);
    if (anchor_prior) problem->RemoveResidualBlock(anchor_prior);
    anchor_prior = problem->AddResidualBlock(
        factors::PosePriorFactor::Create(Eigen::Quaterniond(anchor_mean.linear()),
                                         anchor_mean.translation(),
                                         sqrt_information(anchor_sigma, "PoseGraph anchor prior")),
        nullptr, b.q, b.t);
  }

  static Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
    Eigen::Matrix3d S;
    S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
    return S;
  }

  // Slide the window: keep `window` free keyframes and the anchor before them, held constant or
  // carrying what the dropped keyframes said through its prior (promote_anchor).
  void slide() {
    const int n = static_cast<int>(blocks.size());
    while (n - first_free > config.window) {
      if (config.marginalise_anchor) {
        promote_anchor(first_free);
      } else {
        problem->SetParameterBlockConstant(blocks[static_cast<std::size_t>(first_free)].q);
        problem->SetParameterBlockConstant(blocks[static_cast<std::size_t>(first_free)].t);
      }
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
  impl_->increments.push_back({T_prev_cur, 0.5 * (Sigma_prev_cur + Sigma_prev_cur.transpose())});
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

std::vector<Eigen::Isometry3d> PoseGraph::smoothed_poses(GraphSolveSummary* summary) const {
  const Impl& g = *impl_;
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
