#include "fusion/degeneracy_evidence.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "fusion/odometry_lidar_model.hpp"

namespace afrlio::fusion {
namespace {

// A voxel's own raw returns as a surface (fusion/degeneracy_evidence.hpp): a plane, two surfaces
// (an edge: no normal) or too narrow to tell (one ring).
struct LeafFit {
  enum Kind { kPlane, kEdge, kSparse } kind = kSparse;
  LidarPlaneModel::PlaneFit fit;
};

LeafFit fit_leaf(const VoxelDownsampler::LeafSpread& leaf, const Eigen::Vector3d& p_sensor,
                 const DegeneracyScatterConfig& config) {
  LeafFit out;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(leaf.covariance);  // eigenvalues ascending
  const Eigen::Vector3d l = es.eigenvalues();
  if (!l.allFinite() || !(l(1) >= config.leaf_min_spread * config.leaf_min_spread) ||
      !(l(1) >= config.min_planarity * l(2))) {
    return out;
  }
  // A plane's returns scatter along it by the range noise projected on its normal (the noise is
  // along the ray); two surfaces more.
  const double rms = std::sqrt(std::max(l(0), 0.0));
  const double n_dot_ray = std::abs(es.eigenvectors().col(0).dot(p_sensor.normalized()));
  if (rms > std::max(config.leaf_noise_factor * config.scan_fit.range_sigma * n_dot_ray, config.leaf_min_rms)) {
    out.kind = LeafFit::kEdge;
    return out;
  }
  out.kind = LeafFit::kPlane;
  out.fit.plane.normal = es.eigenvectors().col(0);
  out.fit.plane.rms = rms;
  out.fit.plane.points = leaf.count;
  out.fit.e_mid = es.eigenvectors().col(1);
  out.fit.e_max = es.eigenvectors().col(2);
  out.fit.l_mid = l(1);
  out.fit.l_max = l(2);
  out.fit.count = leaf.count;
  out.fit.planarity = l(1) / l(2);
  return out;
}

// Whether the raw returns of the voxels behind a neighbourhood's centroids lie on its plane: their
// spread along the normal within their voxels, pooled over the voxels by their returns, at most
// what the range noise gives a plane (leaf_noise_factor x range_sigma x |n . ray| per return, at
// least leaf_min_rms). The centroids' own distances are fit_plane()'s test (max_plane_distance). A
// centroid whose voxel is not found (a float-rounded centroid on a leaf face) adds nothing.
bool on_raw_returns(const VoxelDownsampler& leaves, const Neighbours& nb, const Plane& plane,
                    const DegeneracyScatterConfig& config) {
  const double sigma = config.leaf_noise_factor * config.scan_fit.range_sigma;
  double spread = 0.0, allowed = 0.0, returns = 0.0;
  for (int k = 0; k < nb.count; ++k) {
    const Eigen::Vector3d q = nb.points[k].cast<double>();
    const VoxelDownsampler::LeafSpread* leaf = leaves.spread_at(q);
    if (leaf == nullptr) continue;
    const double n = leaf->count;
    const double n_dot_ray = plane.normal.dot(q.normalized());
    spread += n * plane.normal.dot(leaf->covariance * plane.normal);
    allowed += n * sigma * sigma * n_dot_ray * n_dot_ray;
    returns += n;
  }
  return spread <= std::max(allowed, config.leaf_min_rms * config.leaf_min_rms * returns);
}

void check_neighbours(int k, const char* which) {
  if (k < 3 || k > Neighbours::kMax) {
    throw std::invalid_argument(std::string("degeneracy_normal_scatter: ") + which + " must be 3.." +
                                std::to_string(Neighbours::kMax) + ", got " + std::to_string(k) + ".");
  }
}

}  // namespace

DegeneracyScatter degeneracy_normal_scatter(const VoxelMap& scan_map, std::span<const Eigen::Vector3d> points_sensor,
                                            std::span<const double> returns, const VoxelMap& lidar_map,
                                            const Eigen::Isometry3d& T_world_sensor,
                                            const DegeneracyScatterConfig& config,
                                            const VoxelDownsampler* leaves) {
  check_neighbours(config.scan_fit.neighbours, "scan_fit.neighbours");
  if (config.wide_neighbours != 0) check_neighbours(config.wide_neighbours, "wide_neighbours");
  if (config.use_map) check_neighbours(config.map_fit.neighbours, "map_fit.neighbours");
  if (!(config.far_range >= 0.0) || !(config.wide_angle >= 0.0) || !(config.max_weight >= 1.0) ||
      !(config.weight_exponent >= 0.0)) {
    throw std::invalid_argument(
        "degeneracy_normal_scatter: far_range, wide_angle and weight_exponent must be >= 0 and max_weight >= 1.");
  }
  if (!returns.empty() && returns.size() != points_sensor.size()) {
    throw std::invalid_argument("degeneracy_normal_scatter: returns has " + std::to_string(returns.size()) +
                                " entries for " + std::to_string(points_sensor.size()) + " points.");
  }
  if (leaves != nullptr && (!leaves->tracks_spread() || leaves->output_size() != points_sensor.size())) {
    throw std::invalid_argument("degeneracy_normal_scatter: leaves must track their spread and hold the " +
                                std::to_string(points_sensor.size()) + " points (" +
                                std::to_string(leaves->output_size()) + ").");
  }
  if (!(config.leaf_min_returns >= 3) || !(config.leaf_min_spread >= 0.0) || !(config.leaf_noise_factor >= 0.0) ||
      !(config.leaf_min_rms >= 0.0)) {
    throw std::invalid_argument(
        "degeneracy_normal_scatter: leaf_min_returns must be >= 3, leaf_min_spread, leaf_noise_factor and leaf_min_rms "
        ">= 0.");
  }
  DegeneracyScatter out;

  const auto weight = [&](std::size_t i) {
    if (returns.empty()) return 1.0;
    const double n = std::clamp(returns[i], 1.0, config.max_weight);
    return config.weight_exponent == 1.0 ? n : std::pow(n, config.weight_exponent);
  };

  const Eigen::Isometry3d T_sensor_world = T_world_sensor.inverse();
  const double far2 = config.far_range * config.far_range;
  PointToPlaneConfig wide = config.scan_fit;
  wide.neighbours = std::max(config.wide_neighbours, 3);
  // A far point's wide search also answers its five-neighbour one: both searches are exact, so
  // the five nearest within the scan radius are the first of the wide search's, the same points
  // in the same order (ties go to the cell visited first either way; test_ieskf_voxel_map
  // checks it), and one search replaces two for every far point whose five make no plane
  // (the same scatter to the last bit: compared frame by frame on the odometry scenes).
  const bool shared_search = config.wide_neighbours >= config.scan_fit.neighbours;
  const double scan_d2 = config.scan_fit.max_neighbour_distance * config.scan_fit.max_neighbour_distance;
  // A dense point's neighbourhood fit stands if the raw returns behind it lie on it (see the
  // header); sparse points (far surfaces, a return or a few a voxel) keep theirs.
  const auto on_returns = [&](bool dense, const Neighbours& n, const LidarPlaneModel::PlaneFit& f) {
    if (!dense || on_raw_returns(*leaves, n, f.plane, config)) return true;
    ++out.off_surface;
    return false;
  };
  Neighbours nb, nb_wide;
  bool have_wide = false;
  const std::size_t step = static_cast<std::size_t>(std::max(config.stride, 1));
  for (std::size_t i = 0; i < points_sensor.size(); i += step) {
    const Eigen::Vector3d& p = points_sensor[i];
    ++out.tested;
    // Dense: the point's own voxel holds enough returns to tell its surfaces (see the header).
    const VoxelDownsampler::LeafSpread* own = leaves != nullptr ? &leaves->spread(i) : nullptr;
    const bool dense = own != nullptr && own->count >= config.leaf_min_returns;
    if (dense) {
      switch (const LeafFit leaf = fit_leaf(*own, p, config); leaf.kind) {
        case LeafFit::kPlane: {
          const Eigen::Matrix3d nn = LidarPlaneModel::debiased_normal_outer(leaf.fit, config.scan_fit);
          out.scatter.noalias() += weight(i) * nn;
          out.scan_only.noalias() += nn;
          ++out.leaf_planes;
          continue;
        }
        case LeafFit::kEdge:
          ++out.leaf_edges;
          continue;
        case LeafFit::kSparse:
          break;  // one ring across the voxel: the neighbourhood fits below
      }
    }
    const bool far = p.squaredNorm() >= far2;
    have_wide = far && shared_search;
    if (have_wide) {
      wide.max_neighbour_distance = std::max(config.scan_fit.max_neighbour_distance, config.wide_angle * p.norm());
      scan_map.knn(p, wide.neighbours, wide.max_neighbour_distance, nb_wide);
      nb.count = 0;
      for (int j = 0; j < nb_wide.count && j < config.scan_fit.neighbours; ++j) {
        if (!(static_cast<double>(nb_wide.squared_distances[j]) <= scan_d2)) break;
        nb.points[j] = nb_wide.points[j];
        nb.squared_distances[j] = nb_wide.squared_distances[j];
        nb.count = j + 1;
      }
    } else {
      scan_map.knn(p, config.scan_fit.neighbours, config.scan_fit.max_neighbour_distance, nb);
    }
    if (const auto f = LidarPlaneModel::fit(nb, config.scan_fit, config.min_planarity); f && on_returns(dense, nb, *f)) {
      const Eigen::Matrix3d nn = LidarPlaneModel::debiased_normal_outer(*f, config.scan_fit);
      out.scatter.noalias() += weight(i) * nn;
      out.scan_only.noalias() += nn;
      ++out.scan_planes;
      continue;
    }
    if (!far) continue;
    if (config.wide_neighbours > 0) {
      if (!have_wide) {
        wide.max_neighbour_distance = std::max(config.scan_fit.max_neighbour_distance, config.wide_angle * p.norm());
        scan_map.knn(p, wide.neighbours, wide.max_neighbour_distance, nb_wide);
      }
      const auto f = LidarPlaneModel::fit(nb_wide, wide, config.min_planarity);
      if (f && on_returns(dense, nb_wide, *f)) {
        out.scatter.noalias() += weight(i) * LidarPlaneModel::debiased_normal_outer(*f, wide);
        ++out.wide_planes;
        continue;
      }
    }
    if (!config.use_map) continue;
    const Eigen::Vector3d q = T_world_sensor * p;
    lidar_map.knn(q, config.map_fit.neighbours, config.map_fit.max_neighbour_distance, nb);
    const auto f = LidarPlaneModel::fit(nb, config.map_fit, config.min_planarity);
    if (!f) continue;
    // One ring of the map seen edge-on is no surface (fusion/odometry_lidar_model.hpp).
    if (config.map_fit.min_elevation_spread > 0.0 &&
        LidarPlaneModel::elevation_spread(nb, T_sensor_world) < config.map_fit.min_elevation_spread) {
      continue;
    }
    // A world direction; the scan's normals are in the sensor frame.
    LidarPlaneModel::PlaneFit g = *f;
    const Eigen::Matrix3d R = T_sensor_world.linear();
    g.plane.normal = R * f->plane.normal;
    g.e_mid = R * f->e_mid;
    g.e_max = R * f->e_max;
    out.scatter.noalias() += weight(i) * LidarPlaneModel::debiased_normal_outer(g, config.map_fit);
    ++out.map_planes;
  }
  return out;
}

}  // namespace afrlio::fusion
