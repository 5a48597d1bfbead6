#include "fusion/point_to_plane.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

namespace afrlio::fusion {

std::optional<NeighbourPca> neighbour_pca(const Neighbours& neighbours) {
  const int n = neighbours.count;
  if (n < 3) return std::nullopt;
  NeighbourPca pca;
  for (int i = 0; i < n; ++i) pca.centroid += neighbours.points[i].cast<double>();
  pca.centroid /= n;
  // The lower triangle only (what the solver reads), mirrored: the same sums as d d^T's.
  double c00 = 0.0, c10 = 0.0, c20 = 0.0, c11 = 0.0, c21 = 0.0, c22 = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = neighbours.points[i].cast<double>() - pca.centroid;
    c00 += d.x() * d.x();
    c10 += d.y() * d.x();
    c20 += d.z() * d.x();
    c11 += d.y() * d.y();
    c21 += d.z() * d.y();
    c22 += d.z() * d.z();
  }
  const double dn = n;
  Eigen::Matrix3d cov;
  cov << c00 / dn, c10 / dn, c20 / dn, c10 / dn, c11 / dn, c21 / dn, c20 / dn, c21 / dn, c22 / dn;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);  // eigenvalues ascending
  if (eig.info() != Eigen::Success) return std::nullopt;
  pca.eigenvalues = eig.eigenvalues();
  pca.axes = eig.eigenvectors();
  return pca;
}

std::optional<Plane> pca_plane(const Neighbours& neighbours, const NeighbourPca& pca, double max_plane_distance) {
  const int n = neighbours.count;
  Plane plane;
  plane.normal = pca.axes.col(0).normalized();
  plane.centroid = pca.centroid;
  plane.points = n;
  plane.offset = -plane.normal.dot(pca.centroid);
  double sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double dist = plane.normal.dot(neighbours.points[i].cast<double>()) + plane.offset;
    if (std::abs(dist) > max_plane_distance) return std::nullopt;
    sum2 += dist * dist;
  }
  plane.rms = std::sqrt(sum2 / n);
  return plane;
}

std::optional<Plane> fit_plane(const Neighbours& neighbours, int min_points, double max_plane_distance,
                               double min_spread) {
  const int n = neighbours.count;
  if (n < std::max(min_points, 3)) return std::nullopt;
  const std::optional<NeighbourPca> pca = neighbour_pca(neighbours);
  // Below min_spread along the second axis the neighbours are on a line (a single far ring of
  // a spinning LiDAR): the normal about that line is undefined.
  if (!pca || !(pca->eigenvalues(1) > min_spread * min_spread)) return std::nullopt;
  std::optional<Plane> plane = pca_plane(neighbours, *pca, max_plane_distance);
  if (!plane) return std::nullopt;
  for (int i = 1; i < 3; ++i) {
    const Eigen::Vector3d e = pca->axes.col(i);
    plane->tilt_information_inverse.noalias() += e * e.transpose() / (n * pca->eigenvalues(i));
  }
  return plane;
}

double point_to_plane_variance(const Plane& plane, const Eigen::Vector3d& q_world,
                               const Eigen::Vector3d& ray_world, const PointToPlaneConfig& config) {
  const double along_normal = plane.normal.dot(ray_world);
  const int dof = std::max(plane.points - 3, 1);
  const double map_var = std::max(plane.rms * plane.rms * plane.points / dof, config.min_sigma * config.min_sigma);
  const Eigen::Vector3d d = q_world - plane.centroid;
  return along_normal * along_normal * config.range_sigma * config.range_sigma +
         map_var * (1.0 + d.dot(plane.tilt_information_inverse * d));
}

double point_to_plane_residual(const NavState& x, const Eigen::Vector3d& p_body, const Plane& plane,
                               Eigen::Matrix<double, 1, 6>* J_r_pose) {
  const Eigen::Vector3d p_world = x.R_world_body * p_body + x.p_world_body;
  if (J_r_pose != nullptr) {
    // n^T R Exp(dtheta) p = n^T R p - n^T R hat(p) dtheta
    J_r_pose->head<3>() = -(plane.normal.transpose() * x.R_world_body * so3::hat(p_body));
    J_r_pose->tail<3>() = plane.normal.transpose();
  }
  return plane.normal.dot(p_world) + plane.offset;
}

void check_point_to_plane_config(const PointToPlaneConfig& config, const char* who) {
  if (config.neighbours < 3 || config.neighbours > Neighbours::kMax) {
    throw std::invalid_argument(std::string(who) + ": neighbours must be 3.." + std::to_string(Neighbours::kMax) +
                                ", got " + std::to_string(config.neighbours) + ".");
  }
  if (!(config.max_neighbour_distance > 0.0) || !(config.max_plane_distance > 0.0) ||
      !(config.range_sigma >= 0.0) || !(config.min_sigma > 0.0) || !(config.gate_scale > 0.0)) {
    throw std::invalid_argument(std::string(who) +
                                ": distances, min_sigma and gate_scale must be positive and range_sigma >= 0.");
  }
}

void body_scan_points(std::span<const Eigen::Vector3d> points_sensor, const Eigen::Isometry3d& T_body_sensor,
                      std::vector<BodyScanPoint>& out) {
  out.clear();
  out.reserve(points_sensor.size());
  const Eigen::Matrix3d R_body_sensor = T_body_sensor.linear();
  for (const Eigen::Vector3d& p : points_sensor) {
    const double range = p.norm();
    if (!std::isfinite(range) || range < 1e-6) continue;
    out.push_back(BodyScanPoint{T_body_sensor * p, R_body_sensor * (p / range), range});
  }
}

PointToPlaneModel::PointToPlaneModel(const VoxelMap& map, const PointToPlaneConfig& config)
    : map_(map), config_(config) {
  check_point_to_plane_config(config, "PointToPlaneModel");
  if (!(config.min_spread >= 0.0)) {
    throw std::invalid_argument("PointToPlaneModel: min_spread must be >= 0, got " +
                                std::to_string(config.min_spread) + " m.");
  }
}

void PointToPlaneModel::set_scan(std::span<const Eigen::Vector3d> points_sensor,
                                 const Eigen::Isometry3d& T_body_sensor) {
  body_scan_points(points_sensor, T_body_sensor, points_);
  planes_.assign(points_.size(), std::nullopt);
  associated_ = false;
}

bool needs_association(const NavState& x, int iteration, bool associated, const NavState& associated_at,
                       const PointToPlaneConfig& config) {
  if (iteration == 0 || !associated) return true;
  const StateVector moved = x.boxminus(associated_at);
  return moved.segment<3>(StateIndex::kPos).norm() > config.reassociate_translation ||
         moved.segment<3>(StateIndex::kRot).norm() > config.reassociate_rotation;
}

void PointToPlaneModel::associate(const NavState& x) {
  for_each_neighbourhood(x, points_, map_, config_, [&](std::size_t i, const Neighbours& neighbours) {
    planes_[i] = fit_plane(neighbours, config_.neighbours, config_.max_plane_distance, config_.min_spread);
  });
  associated_at_ = x;
  associated_ = true;
}

void PointToPlaneModel::linearize(const NavState& x, int iteration, NormalEquations& eq) {
  if (needs_association(x, iteration, associated_, associated_at_, config_)) associate(x);
  matched_ = add_plane_rows(
      x, points_, config_, [&](std::size_t i) { return planes_[i] ? &*planes_[i] : nullptr; },
      [&](std::size_t i, const Eigen::Vector3d& q_world, const Eigen::Vector3d& ray_world) -> std::optional<double> {
        return 1.0 / point_to_plane_variance(*planes_[i], q_world, ray_world, config_);
      },
      eq, pose_information_);
}

}  // namespace afrlio::fusion
