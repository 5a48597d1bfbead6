#include "fusion/odometry_lidar_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

namespace afrlio::fusion {

namespace {

// Below this middle eigenvalue (m^2) the neighbours are on a line (fit_plane()'s test).
constexpr double kMinSpread = 1e-4;

}  // namespace

Eigen::Matrix3d LidarPlaneModel::debiased_normal_outer(const PlaneFit& f, const PointToPlaneConfig& config) {
  const double var_fit = std::max(f.plane.rms * f.plane.rms, config.range_sigma * config.range_sigma) / f.count;
  return f.plane.normal * f.plane.normal.transpose() - (var_fit / f.l_mid) * f.e_mid * f.e_mid.transpose() -
         (var_fit / f.l_max) * f.e_max * f.e_max.transpose();
}

Eigen::Matrix3d LidarPlaneModel::scan_normal_scatter(const VoxelMap& scan_map, std::span<const Eigen::Vector3d> points,
                                                     const PointToPlaneConfig& config, double min_planarity,
                                                     int stride) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  Neighbours nb;
  const std::size_t step = static_cast<std::size_t>(std::max(stride, 1));
  for (std::size_t i = 0; i < points.size(); i += step) {
    const Eigen::Vector3d& p = points[i];
    scan_map.knn(p, config.neighbours, config.max_neighbour_distance, nb);
    const auto f = fit(nb, config, min_planarity);
    if (f) scatter.noalias() += debiased_normal_outer(*f, config);
  }
  return scatter;
}

LidarPlaneModel::LidarPlaneModel(const VoxelMap& map, const PointToPlaneConfig& config, double min_planarity,
                                 double scatter_min_planarity, bool plane_uncertainty)
    : map_(map),
      config_(config),
      min_planarity_(min_planarity),
      scatter_min_planarity_(scatter_min_planarity),
      plane_uncertainty_(plane_uncertainty) {
  check_point_to_plane_config(config, "LidarPlaneModel");
  if (!(min_planarity >= 0.0 && min_planarity <= 1.0) ||
      !(scatter_min_planarity >= 0.0 && scatter_min_planarity <= min_planarity)) {
    throw std::invalid_argument(
        "LidarPlaneModel: min_planarity must be in [0, 1] and scatter_min_planarity in [0, min_planarity].");
  }
}

std::optional<LidarPlaneModel::PlaneFit> LidarPlaneModel::fit(const Neighbours& nb, const PointToPlaneConfig& config,
                                                              double min_planarity) {
  const int n = nb.count;
  if (n < std::max(config.neighbours, 3)) return std::nullopt;
  const std::optional<NeighbourPca> pca = neighbour_pca(nb);
  if (!pca) return std::nullopt;
  const Eigen::Vector3d& l = pca->eigenvalues;
  if (!(l(1) > kMinSpread) || !(l(1) >= min_planarity * l(2))) return std::nullopt;
  const std::optional<Plane> plane = pca_plane(nb, *pca, config.max_plane_distance);
  if (!plane) return std::nullopt;
  PlaneFit f;
  f.plane = *plane;
  f.centroid = pca->centroid;
  f.e_mid = pca->axes.col(1);
  f.e_max = pca->axes.col(2);
  f.l_mid = l(1);
  f.l_max = l(2);
  f.count = n;
  f.planarity = l(1) / l(2);
  return f;
}

double LidarPlaneModel::variance(const PlaneFit& f, const Eigen::Vector3d& p_world, const Eigen::Vector3d& u_world,
                                 const PointToPlaneConfig& config, bool plane_uncertainty) {
  const double along_normal = f.plane.normal.dot(u_world);
  const double map_var = std::max(f.plane.rms * f.plane.rms, config.min_sigma * config.min_sigma);
  const Eigen::Vector3d d = p_world - f.centroid;
  const double d_mid = d.dot(f.e_mid), d_max = d.dot(f.e_max);
  const double plane_var = map_var * (1.0 + d_mid * d_mid / f.l_mid + d_max * d_max / f.l_max) / f.count;
  return along_normal * along_normal * config.range_sigma * config.range_sigma + map_var +
         (plane_uncertainty ? plane_var : 0.0);
}

void LidarPlaneModel::set_scan(std::span<const Eigen::Vector3d> points_sensor,
                               const Eigen::Isometry3d& T_body_sensor) {
  T_body_sensor_ = T_body_sensor;
  body_scan_points(points_sensor, T_body_sensor, points_);
  fits_.assign(points_.size(), std::nullopt);
  associated_ = false;
  matched_ = 0;
  pose_information_.setZero();
  normal_scatter_.setZero();
}

namespace {

// The lowest and highest sine of elevation of the neighbours seen from the sensor (one square root
// a neighbour, no atan2 in the per-point path), stopping once they span stop_at.
struct SineRange {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
};
SineRange sine_range(const Neighbours& nb, const Eigen::Isometry3d& T_sensor_world, double stop_at) {
  SineRange r;
  for (int k = 0; k < nb.count && !(r.hi - r.lo >= stop_at); ++k) {
    const Eigen::Vector3d d = T_sensor_world * nb.points[k].cast<double>();
    const double n = d.norm();
    if (!(n > 0.0)) continue;
    r.lo = std::min(r.lo, d.z() / n);
    r.hi = std::max(r.hi, d.z() / n);
  }
  return r;
}

// An elevation spread de is a sine spread cos(e) de to first order.
double spread_of(const SineRange& r) {
  if (!(r.hi >= r.lo)) return 0.0;
  const double mid = 0.5 * (r.lo + r.hi);
  return (r.hi - r.lo) / std::sqrt(std::max(1.0 - mid * mid, 1e-12));
}

}  // namespace

double LidarPlaneModel::elevation_spread(const Neighbours& nb, const Eigen::Isometry3d& T_sensor_world) {
  return spread_of(sine_range(nb, T_sensor_world, std::numeric_limits<double>::infinity()));
}

bool LidarPlaneModel::spans_elevation(const Neighbours& nb, const Eigen::Isometry3d& T_sensor_world,
                                      double min_spread) {
  // The spread divides hi - lo by a cosine of at most 1, so it is no smaller (also rounded).
  const SineRange r = sine_range(nb, T_sensor_world, min_spread);
  return r.hi - r.lo >= min_spread || spread_of(r) >= min_spread;
}

void LidarPlaneModel::associate(const NavState& x) {
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  T_world_body.linear() = x.R_world_body;
  T_world_body.translation() = x.p_world_body;
  const Eigen::Isometry3d T_sensor_world = (T_world_body * T_body_sensor_).inverse();
  for_each_neighbourhood(x, points_, map_, config_, [&](std::size_t i, const Neighbours& nb) {
    std::optional<PlaneFit>& f = fits_[i];
    // One scan line seen edge-on (the header says why) gives no plane whatever the fit: tested
    // first, it spares the fit's eigen-decomposition (half the neighbourhoods of the clear scene).
    if (config_.min_elevation_spread > 0.0 && !spans_elevation(nb, T_sensor_world, config_.min_elevation_spread)) {
      f.reset();
      return;
    }
    f = fit(nb, config_, scatter_min_planarity_);
  });
  associated_at_ = x;
  associated_ = true;
}

void LidarPlaneModel::linearize(const NavState& x, int iteration, NormalEquations& eq) {
  if (needs_association(x, iteration, associated_, associated_at_, config_)) associate(x);
  normal_scatter_.setZero();
  matched_ = add_plane_rows(
      x, points_, config_, [&](std::size_t i) { return fits_[i] ? &fits_[i]->plane : nullptr; },
      [&](std::size_t i, const Eigen::Vector3d& p_world, const Eigen::Vector3d& ray_world) -> std::optional<double> {
        const PlaneFit& f = *fits_[i];
        // Less the fit noise, so that a plain tunnel's scatter tends to zero along its axis as the
        // simulator's truth on the true normals does, instead of to the noise floor.
        normal_scatter_.noalias() += debiased_normal_outer(f, config_);
        if (f.planarity < min_planarity_) return std::nullopt;  // the degeneracy test only
        return 1.0 / variance(f, p_world, ray_world, config_, plane_uncertainty_);
      },
      eq, pose_information_);
}

}  // namespace afrlio::fusion
