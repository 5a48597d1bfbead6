#pragma once
// Radar scan-to-submap residuals (issue 6, item 5). A 4D radar cloud is sparse (hundreds of
// points) and its angular noise makes a detection at 30 m uncertain by decimetres across the line
// of sight (anchors.md: 1 deg azimuth, 2 deg elevation resolution), so the LiDAR's point-to-plane
// model (k neighbours on a 0.1 m-thick plane) finds almost no planes in a radar map. Each static
// detection is instead matched to the distribution of its k nearest radar-map points (NDT-like,
// the distribution-to-distribution form of GICP):
//   r = R_world_body p_body + p_world_body - mu          (mu: mean of the neighbours, world)
//   C = R C_body R^T + Sigma_nbr + map_sigma^2 I         (3x3, the residual's covariance)
//   J_r_theta = -R hat(p_body),  J_r_p = I               (right perturbation R Exp(dtheta))
// with C_body the detection's covariance from its range / azimuth / elevation noise,
//   C_sensor = s_r^2 u u^T + (rho s_az)^2 e_az e_az^T + (rho s_el)^2 e_el e_el^T,
// rotated into the body frame. Sigma_nbr is the neighbours' sample covariance: along a wall it is
// wide, across it narrow, so a detection constrains the pose across the surface it hit. Residuals
// whose Mahalanobis distance r^T C^-1 r exceeds chi2_gate are dropped (outliers, ghosts).
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fusion/ieskf.hpp"
#include "fusion/voxel_map.hpp"

namespace afrlio::fusion {

struct RadarMatchConfig {
  int neighbours = 5;                  // k of the neighbourhood distribution (3..16)
  double max_neighbour_distance = 2.5; // m; farther map points are not neighbours
  double range_sigma = 0.15;           // m, detection range noise (range resolution 0.25 m)
  double azimuth_sigma_deg = 0.5;      // half the 1 deg azimuth resolution
  double elevation_sigma_deg = 1.0;    // half the 2 deg elevation resolution
  double map_sigma = 0.15;             // m, floor added to the neighbourhood covariance
  double chi2_gate = 11.34;            // 3-dof chi-square 99% quantile
  // The residuals of one frame are correlated (one radar, one map); their information is
  // divided by this so that hundreds of them do not make the filter over-confident.
  double information_scale = 0.25;
  int min_matches = 10;                // fewer matches: the frame adds no geometry residual
  double reassociate_translation = 0.1;  // m, as PointToPlaneConfig
  double reassociate_rotation = 0.01;    // rad
};

class RadarSubmapModel : public MeasurementModel {
 public:
  // The map must outlive the model; it is only read. Throws std::invalid_argument on a bad config.
  explicit RadarSubmapModel(const VoxelMap& map, const RadarMatchConfig& config = {});

  // Static detections in the radar frame and the mounting T_body_radar. Non-finite points and
  // points at the sensor origin are dropped. Replaces the previous scan.
  void set_scan(std::span<const Eigen::Vector3d> points_radar, const Eigen::Isometry3d& T_body_radar);
  void clear();

  void linearize(const NavState& x, int iteration, NormalEquations& eq) override;

  std::size_t size() const { return points_.size(); }
  int matched() const { return matched_; }  // residuals used in the last linearisation

  // The residual of one detection against a neighbourhood mean, with J_r_pose = [J_r_theta J_r_p].
  static Eigen::Vector3d residual(const NavState& x, const Eigen::Vector3d& p_body,
                                  const Eigen::Vector3d& mu, Eigen::Matrix<double, 3, 6>* J_r_pose = nullptr);

 private:
  struct ScanPoint {
    Eigen::Vector3d p_body;
    Eigen::Matrix3d C_body;  // detection covariance, body axes
  };
  struct Match {
    bool valid = false;
    Eigen::Vector3d mu = Eigen::Vector3d::Zero();
    Eigen::Matrix3d Sigma = Eigen::Matrix3d::Zero();
  };

  void associate(const NavState& x);

  const VoxelMap& map_;
  RadarMatchConfig config_;
  std::vector<ScanPoint> points_;
  std::vector<Match> matches_;
  NavState associated_at_;
  bool associated_ = false;
  int matched_ = 0;
};

}  // namespace afrlio::fusion
