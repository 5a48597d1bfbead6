#pragma once
// Scan-to-map point-to-plane residuals (paper section III-C; FAST-LIO2's measurement model).
// For a scan point p_body (body frame) and a plane n^T q + d = 0 fitted to its k nearest map
// neighbours (world frame):
//   r = n^T (R_world_body p_body + p_world_body) + d
//   J_r_theta = -n^T R hat(p_body)   (right perturbation R Exp(dtheta))
//   J_r_p     =  n^T
// and zero for the other 12 error-state components. Per-point noise (R_j of equation 4):
//   sigma_j^2 = (n^T R u_body)^2 range_sigma^2 + s^2 (1 + d^T A d),   s^2 = max(rms^2 k/(k-3), min_sigma^2)
// u the unit ray from the sensor (the range noise seen along the normal); s^2 the map points'
// noise estimated from the fit (the map's thickness); d = q - centroid and
// A = sum_i e_i e_i^T / (k lambda_i) over the two in-plane principal axes: the variance of the
// fitted normal (a PCA fit of k points tilts by s / sqrt(k lambda_i) about each in-plane axis)
// seen at the query. Sparse, nearly collinear or off-centre neighbourhoods weigh less.
#include <cmath>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fusion/ieskf.hpp"
#include "fusion/ieskf_config.hpp"
#include "fusion/voxel_map.hpp"

namespace afrlio::fusion {

struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit
  double offset = 0.0;                                // d in n^T q + d = 0
  double rms = 0.0;                                   // RMS distance of the fitted points, m
  int points = 0;                                     // k
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d tilt_information_inverse = Eigen::Matrix3d::Zero();  // A above, 1/m^2
};

// The principal axes of a neighbourhood: its centroid and the eigen-decomposition of its per-point
// covariance, eigenvalues ascending (axes.col(i) is the axis of eigenvalues(i)). Both scan-to-map
// models fit their planes from it. nullopt for fewer than 3 neighbours or if the solver fails.
struct NeighbourPca {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();  // m^2
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
};
std::optional<NeighbourPca> neighbour_pca(const Neighbours& neighbours);

// The plane through pca's centroid normal to its smallest axis, with the RMS distance of the
// neighbours from it (and centroid, points); nullopt if any is farther than max_plane_distance
// (FAST-LIO2's 0.1 m rejection). tilt_information_inverse is left zero.
std::optional<Plane> pca_plane(const Neighbours& neighbours, const NeighbourPca& pca, double max_plane_distance);

// Least-squares plane (PCA) through the neighbours. nullopt when there are fewer than
// min_points, the points are nearly collinear (second principal standard deviation below
// min_spread), or any point is farther than max_plane_distance from the plane (FAST-LIO2's
// 0.1 m rejection).
std::optional<Plane> fit_plane(const Neighbours& neighbours, int min_points, double max_plane_distance,
                               double min_spread = 0.05);

// The variance of the point-to-plane residual of a world point q (formula above).
double point_to_plane_variance(const Plane& plane, const Eigen::Vector3d& q_world,
                               const Eigen::Vector3d& ray_world, const PointToPlaneConfig& config);

// Whether a scan-to-map model must search its neighbours again at this iterate: on the first
// iteration, before any search, or once x has moved farther than config.reassociate_translation /
// reassociate_rotation from the pose of the last search.
bool needs_association(const NavState& x, int iteration, bool associated, const NavState& associated_at,
                       const PointToPlaneConfig& config);

// The residual above; J_r_pose (optional) = [J_r_theta J_r_p].
double point_to_plane_residual(const NavState& x, const Eigen::Vector3d& p_body, const Plane& plane,
                               Eigen::Matrix<double, 1, 6>* J_r_pose = nullptr);

// Throws std::invalid_argument naming `who` unless config.neighbours is 3..Neighbours::kMax, the
// distances, min_sigma and gate_scale are positive and range_sigma >= 0 (both models check it).
void check_point_to_plane_config(const PointToPlaneConfig& config, const char* who);

// A scan point of the scan-to-map models in the body frame, with its unit ray from the sensor.
struct BodyScanPoint {
  Eigen::Vector3d p_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d ray_body = Eigen::Vector3d::UnitX();  // unit
  double range = 0.0;                                    // m, from the sensor
};

// A scan in the sensor frame to the body frame (both models' set_scan): non-finite points and
// points at the sensor origin are dropped. `out` is overwritten.
void body_scan_points(std::span<const Eigen::Vector3d> points_sensor, const Eigen::Isometry3d& T_body_sensor,
                      std::vector<BodyScanPoint>& out);

// Both models' association loop: visit(i, neighbours) with the k nearest map points of each scan
// point at the iterate x.
template <class Visit>
void for_each_neighbourhood(const NavState& x, std::span<const BodyScanPoint> points, const VoxelMap& map,
                            const PointToPlaneConfig& config, Visit&& visit) {
  Neighbours neighbours;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d q_world = x.R_world_body * points[i].p_body + x.p_world_body;
    map.knn(q_world, config.neighbours, config.max_neighbour_distance, neighbours);
    visit(i, neighbours);
  }
}

// Both models' linearisation loop: every scan point whose plane_of(i) is not null and whose
// residual passes FAST-LIO2's gate |r| < gate_scale sqrt(range) is offered to
// inverse_variance(i, q_world, ray_world), which returns its row's weight 1 / sigma^2 (nullopt:
// not used). The rows go into eq, their information into `information` (zeroed first).
// Returns the rows added.
template <class PlaneOf, class InverseVariance>
int add_plane_rows(const NavState& x, std::span<const BodyScanPoint> points, const PointToPlaneConfig& config,
                   PlaneOf&& plane_of, InverseVariance&& inverse_variance, NormalEquations& eq,
                   Eigen::Matrix<double, 6, 6>& information) {
  information.setZero();
  int rows = 0;
  Eigen::Matrix<double, 1, 6> J;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Plane* plane = plane_of(i);
    if (plane == nullptr) continue;
    const double r = point_to_plane_residual(x, points[i].p_body, *plane, &J);
    if (!(std::abs(r) < config.gate_scale * std::sqrt(points[i].range))) continue;  // also NaN
    const Eigen::Vector3d q_world = x.R_world_body * points[i].p_body + x.p_world_body;
    const std::optional<double> inv_var = inverse_variance(i, q_world, Eigen::Vector3d(x.R_world_body * points[i].ray_body));
    if (!inv_var) continue;
    eq.add_pose_row(r, J, *inv_var);
    information.noalias() += J.transpose() * *inv_var * J;
    ++rows;
  }
  return rows;
}

class PointToPlaneModel : public MeasurementModel {
 public:
  // The map must outlive the model; it is only read.
  explicit PointToPlaneModel(const VoxelMap& map, const PointToPlaneConfig& config = {});

  // A scan in the sensor frame with the sensor's mounting T_body_sensor. Non-finite points and
  // points at the sensor origin are dropped. Replaces the previous scan.
  void set_scan(std::span<const Eigen::Vector3d> points_sensor, const Eigen::Isometry3d& T_body_sensor);

  void linearize(const NavState& x, int iteration, NormalEquations& eq) override;

  std::size_t size() const { return points_.size(); }
  // From the last linearisation: residuals used, and their information in the pose block
  // [dtheta dp] (the matrix a degeneracy test looks at).
  int matched() const { return matched_; }
  const Eigen::Matrix<double, 6, 6>& pose_information() const { return pose_information_; }

 private:
  void associate(const NavState& x);

  const VoxelMap& map_;
  PointToPlaneConfig config_;
  std::vector<BodyScanPoint> points_;
  std::vector<std::optional<Plane>> planes_;  // per point, from the last association
  NavState associated_at_;
  bool associated_ = false;
  int matched_ = 0;
  Eigen::Matrix<double, 6, 6> pose_information_ = Eigen::Matrix<double, 6, 6>::Zero();
};

}  // namespace afrlio::fusion
