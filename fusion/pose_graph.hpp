#pragma once
// The sliding-window pose graph of the paper's section III-D, on Ceres (kept behind a pimpl: this
// header includes no Ceres).
//
// Variables: one SE(3) pose T_world_body per keyframe, a quaternion on
// ceres::EigenQuaternionManifold and a translation in R^3 (two parameter blocks).
// Once the GPS is aligned, one more variable: the odometry-to-ENU alignment T_enu_world (yaw and
// translation, 4 DoF: gravity fixes roll and pitch), started from the closed-form fit of the first
// fixes (gps_alignment.hpp) and refined by every fix after them, so a heading error of that first
// fit is corrected by the fixes instead of bending the trajectory.
// Factors: odometry between-factors (fusion/factors/between_factor.hpp) weighted by the square
// root of the inverse odometry covariance, and weighted GPS position factors in ENU through the
// alignment (fusion/factors/gps_enu_factor.hpp), equation (9):
//   argmin_x  sum |r(z_RLIO, x)|^2_Sigma^-1 + sum rho_k |r(z_GPS, x)|^2_Sigma^-1.
//
// Bounded cost per update: the newest `window` keyframes are free; the keyframe just before them,
// the anchor, is held constant (conditioning on the old estimate, the default) or, with
// GraphConfig::marginalise_anchor, carries what the dropped keyframes said as a Gaussian prior on
// its pose (an extended Kalman filter along the chain of dropped keyframes: pose_graph.cpp's
// promote_anchor), so that after a long outage the window is as uncertain as the odometry made it
// and the fixes after it can pull it back. Older keyframes and their between-factors leave the
// Ceres problem; their GPS factors stay, exactly, as one factor on the alignment
// (fusion/alignment_statistics.hpp). The first keyframe fixes the gauge. Each optimize() runs at
// most `max_iterations` Levenberg-Marquardt iterations from the previous solution.
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fusion/backend_config.hpp"

namespace afrlio::fusion {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// U = L^T with Sigma^-1 = L L^T, so that |U e|^2 = e^T Sigma^-1 e. Throws std::invalid_argument
// when Sigma is not finite, symmetric and positive definite (`what` names it in the message).
Eigen::MatrixXd sqrt_information(const Eigen::MatrixXd& Sigma, const char* what);

struct GraphSolveSummary {
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  int free_keyframes = 0;
  int residual_blocks = 0;
};

class PoseGraph {
 public:
  explicit PoseGraph(const GraphConfig& config);
  ~PoseGraph();
  PoseGraph(PoseGraph&&) noexcept;
  PoseGraph& operator=(PoseGraph&&) noexcept;
  PoseGraph(const PoseGraph&) = delete;
  PoseGraph& operator=(const PoseGraph&) = delete;

  // Adds a keyframe with its initial estimate. Every keyframe after the first is tied to the
  // previous one by the measured increment T_prev_cur with covariance Sigma_prev_cur (order
  // [dtheta; dp], right perturbation: see between_factor.hpp). Returns the keyframe index.
  int add_keyframe(const Eigen::Isometry3d& T_world_body_initial,
                   const Eigen::Isometry3d& T_prev_cur, const Matrix6d& Sigma_prev_cur);
  int add_first_keyframe(const Eigen::Isometry3d& T_world_body);

  // Adds the alignment variable, started at T_enu_world_initial (its yaw and translation; roll
  // and pitch are ignored). Throws std::invalid_argument when called twice or with a non-finite pose.
  void set_alignment(const Eigen::Isometry3d& T_enu_world_initial);
  bool has_alignment() const;
  // The current estimate of ENU from world (identity before set_alignment).
  Eigen::Isometry3d T_enu_world() const;

  // A GNSS fix of a point fixed in keyframe k's body frame: p_enu ~ T_enu_world T_world_k
  // p_k_point with the reported sigma_h (east, north) and sigma_v (up), weight rho in (0, 1].
  // A keyframe older than the window constrains only the alignment. Throws std::invalid_argument
  // before set_alignment, for a keyframe that does not exist, a weight outside (0, 1], a sigma
  // not > 0 or a non-finite position.
  // t_fix: the fix's time, which orders the fixes' slow error in smoothed_poses (NaN: unknown,
  // taken as independent of the fix before).
  void add_gps_factor(int k, const Eigen::Vector3d& p_k_point, const Eigen::Vector3d& p_enu,
                      double sigma_h, double sigma_v, double weight,
                      double t_fix = std::numeric_limits<double>::quiet_NaN());
  // The marginal covariance of keyframe k's translation in the current solution ((J^T J)^-1 at
  // it, in an order fixed by the graph alone), or nothing when k is not free or the problem is
  // rank deficient.
  std::optional<Eigen::Matrix3d> translation_covariance(int k) const;
  // Fixes kept only as the alignment's factor (their keyframes left the problem).
  int folded_gps_fixes() const;

  GraphSolveSummary optimize();

  // The whole trajectory smoothed once more, after the run: every keyframe free but the first
  // (the gauge), every between-factor, every GPS factor with the weight the gate gave it online
  // and its slow error as a Gauss-Markov bias (GraphConfig::smoothing), and the alignment, solved
  // to convergence from the current estimate. The paper's graph (iSAM2, no window) keeps every
  // keyframe, so the fixes after a tunnel also correct the poses inside it; the sliding window
  // cannot, being causal. Returns the smoothed T_world_body of every keyframe (the current ones
  // when the solve fails) and leaves the window untouched. Cost O(keyframes) per iteration.
  std::vector<Eigen::Isometry3d> smoothed_poses(GraphSolveSummary* summary = nullptr) const;

  int size() const;
  bool is_free(int k) const;
  Eigen::Isometry3d pose(int k) const;
  std::vector<Eigen::Isometry3d> poses() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace afrlio::fusion
