#pragma once
// The LiDAR scan-to-map measurement model of the front end: fusion/point_to_plane.hpp's
// residual, Jacobian and per-point noise, with one more test on each neighbourhood.
//
// Why: a VLP-16 samples a far wall along its rings, 2 deg apart (2.5 m at 70 m), so the k nearest
// map points of a far point often lie on ONE ring: a horizontal line whose only "thickness" is
// the range noise. fit_plane() accepts it (every point is within 0.1 m of the plane through the
// line) but the normal it picks is arbitrary across the line, typically vertical on a wall; the
// residual then measures the point's height above the ring, which changes as the robot moves, and
// pitch and yaw drift by about 0.1 deg per scan (measured on the clear scene). A neighbourhood is a
// plane only if it spans two directions: with the eigenvalues l0 <= l1 <= l2 of the neighbours'
// covariance, l1 >= min_planarity * l2 (a line: l1 / l2 ~ noise^2 / length^2, ~0.005 here; a
// patch of five points: 0.1 - 1).
//
// The fitted plane itself is uncertain: with map noise sigma_m along the normal, k neighbours
// and per-point variances l_mid, l_max of the neighbourhood along its in-plane axes, the
// normal tilts by about sigma_m / sqrt(k l) and the centroid moves by sigma_m / sqrt(k), so a
// scan point at in-plane offsets (d_mid, d_max) from the centroid has the residual variance
//   sigma^2 = (n^T R u)^2 range_sigma^2 + sigma_m^2 (1 + (1 + d_mid^2 / l_mid + d_max^2 / l_max) / k),
// sigma_m^2 = max(plane_rms^2, min_sigma^2): fusion/point_to_plane.hpp's noise plus the plane's.
// Small, thin neighbourhoods (far walls seen along two rings) then weigh little; their normals
// are tilted by the range noise along the rays, which biases pitch otherwise.
//
// One ring seen edge-on: where a ring bends round a building's corner, or runs along the
// ground far away, its points span two directions and pass the test above, but they are one
// scan line: the "plane" through them contains the sensor's rays (elevation constant as seen
// from the sensor), its normal is near vertical, and the residual measures how the ring's
// height changes with the sensor's distance, not a surface. With PointToPlaneConfig::
// min_elevation_spread > 0 a neighbourhood whose points span less elevation than that, seen from
// the sensor at the iterate, is rejected.
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fusion/ieskf.hpp"
#include "fusion/point_to_plane.hpp"
#include "fusion/voxel_map.hpp"

namespace afrlio::fusion {

class LidarPlaneModel : public MeasurementModel {
 public:
  // The map must outlive the model; it is only read. Residuals use neighbourhoods with
  // l1 >= min_planarity l2; the normal scatter of the degeneracy test uses the looser
  // scatter_min_planarity (<= min_planarity: far walls seen along two rings still tell which
  // way the surfaces face, though their normals are too tilted to register against).
  // plane_uncertainty adds the fitted plane's own variance (above) to each residual's.
  LidarPlaneModel(const VoxelMap& map, const PointToPlaneConfig& config, double min_planarity,
                  double scatter_min_planarity = 0.1, bool plane_uncertainty = true);

  // Scan points in the sensor frame with T_body_sensor; non-finite points and points at the
  // origin are dropped. Replaces the previous scan.
  void set_scan(std::span<const Eigen::Vector3d> points_sensor, const Eigen::Isometry3d& T_body_sensor);

  void linearize(const NavState& x, int iteration, NormalEquations& eq) override;

  std::size_t size() const { return points_.size(); }
  int matched() const { return matched_; }
  // Information of the last linearisation in the pose block [dtheta dp].
  const Eigen::Matrix<double, 6, 6>& pose_information() const { return pose_information_; }
  // sum n n^T over the points of the last linearisation that found a plane at the looser
  // scatter_min_planarity and passed the gate (unweighted; the degeneracy
  // test, like the simulator's truth, looks at the directions of the normals alone).
  const Eigen::Matrix3d& normal_scatter() const { return normal_scatter_; }

  struct PlaneFit {
    Plane plane;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    Eigen::Vector3d e_mid = Eigen::Vector3d::Zero(), e_max = Eigen::Vector3d::Zero();  // in-plane axes
    double l_mid = 0.0, l_max = 0.0;  // per-point variances along them, m^2
    int count = 0;
    double planarity = 0.0;  // l_mid / l_max
  };
  // fit_plane()'s tests (at least config.neighbours points, not collinear, none farther than
  // max_plane_distance from the plane) plus the two-direction test above.
  static std::optional<PlaneFit> fit(const Neighbours& neighbours, const PointToPlaneConfig& config,
                                     double min_planarity);
  // n n^T of a fitted plane less the expected tilt of its normal by the noise: variance
  // sigma^2 / (k l) towards each in-plane axis (the slope of a k-point least-squares fit, sigma the
  // fit's RMS or the range noise, whichever is larger), which adds that much along the axis to
  // E[n n^T]. Every normal scatter of the front end sums these (also fusion/degeneracy_evidence.hpp).
  static Eigen::Matrix3d debiased_normal_outer(const PlaneFit& fit, const PointToPlaneConfig& config);
  // sum over the points of a scan of n n^T less the fit noise (as normal_scatter()), with each
  // point's plane fitted to its neighbours in the scan itself (scan_map holds the same points),
  // so that it describes what the LiDAR sees now rather than what the map has already matched
  // (entering a tunnel, the new walls ahead are not in the map yet, the structures behind are).
  // Every stride-th point is fitted (the neighbours come from all of them): the measure is a
  // ratio of sums, a regular subsample estimates it at a fraction of the kNN cost.
  static Eigen::Matrix3d scan_normal_scatter(const VoxelMap& scan_map, std::span<const Eigen::Vector3d> points,
                                             const PointToPlaneConfig& config, double min_planarity,
                                             int stride = 1);
  // Largest minus smallest elevation of the neighbours in the sensor frame (rad, to first order).
  static double elevation_spread(const Neighbours& neighbours, const Eigen::Isometry3d& T_sensor_world);
  // elevation_spread(neighbours, T_sensor_world) >= min_spread, to the bit, stopping at the first
  // neighbours that span min_spread (the spread is at least hi - lo).
  static bool spans_elevation(const Neighbours& neighbours, const Eigen::Isometry3d& T_sensor_world,
                              double min_spread);
  // The residual variance above for a point at p_world with ray direction u_world.
  static double variance(const PlaneFit& fit, const Eigen::Vector3d& p_world, const Eigen::Vector3d& u_world,
                         const PointToPlaneConfig& config, bool plane_uncertainty = true);

 private:
  void associate(const NavState& x);

  const VoxelMap& map_;
  PointToPlaneConfig config_;
  double min_planarity_;
  double scatter_min_planarity_;
  bool plane_uncertainty_;
  Eigen::Isometry3d T_body_sensor_ = Eigen::Isometry3d::Identity();
  std::vector<BodyScanPoint> points_;
  std::vector<std::optional<PlaneFit>> fits_;  // per point, from the last association
  NavState associated_at_;
  bool associated_ = false;
  int matched_ = 0;
  Eigen::Matrix<double, 6, 6> pose_information_ = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix3d normal_scatter_ = Eigen::Matrix3d::Zero();
};

}  // namespace afrlio::fusion
