#pragma once
// Private to fusion/ (includes Ceres): the state behind PoseGraph's pimpl, shared by
// pose_graph.cpp (the sliding window) and pose_graph_smoothing.cpp (the final smoothing).
#include <deque>
#include <memory>
#include <vector>

#include <ceres/ceres.h>

#include <Eigen/Cholesky>

#include "fusion/alignment_statistics.hpp"
#include "fusion/factors/alignment_prior_factor.hpp"
#include "fusion/factors/pose_prior_factor.hpp"
#include "fusion/pose_graph.hpp"
#include "fusion/pose_graph_frames.hpp"
#include "fusion/state.hpp"

namespace afrlio::fusion {
namespace pose_graph_detail {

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

}  // namespace pose_graph_detail

struct PoseGraph::Impl {
  using PoseBlock = pose_graph_detail::PoseBlock;
  using GpsRecord = pose_graph_detail::GpsRecord;
  using GpsFactorRecord = pose_graph_detail::GpsFactorRecord;
  GraphConfig config;
  // Shared by every quaternion block; declared before the problem so that it outlives it.
  std::unique_ptr<ceres::Manifold> quaternion_manifold;
  std::unique_ptr<ceres::Problem> problem;
  // A deque keeps element addresses stable: Ceres holds pointers into the blocks.
  std::deque<PoseBlock> blocks;
  std::deque<std::vector<GpsRecord>> gps;  // per keyframe, while it is in the problem
  // Per keyframe, while it is in the problem: the residual blocks whose oldest keyframe it is (the
  // between-factor to the next keyframe, its GPS factors), in the order they were added. They
  // leave the problem in that order (slide()) and are listed in it for the covariance
  // (PoseGraph::translation_covariance): Ceres' own bookkeeping of a parameter block's residuals
  // is a hash set of pointers, whose order (and with it the order of the problem's residuals, so
  // the last bits of every solve) moved with the heap's addresses from run to run.
  std::deque<std::vector<ceres::ResidualBlockId>> residuals;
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
        H.leftCols<3>() = -R_enu_world * T_a.linear() * so3::hat(g.p_k_point);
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
      // Every residual block on keyframe i: the between-factor from i - 1 left with i - 1, the
      // anchor's prior is on a later keyframe.
      for (const ceres::ResidualBlockId id : residuals[i]) problem->RemoveResidualBlock(id);
      residuals[i].clear();
      residuals[i].shrink_to_fit();
      problem->RemoveParameterBlock(b.q);
      problem->RemoveParameterBlock(b.t);
      ++first_in_problem;
    }
    if (folded_any) refresh_folded_block();
  }
};

}  // namespace afrlio::fusion
