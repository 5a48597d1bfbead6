#pragma once
// Scan downsampling that keeps measured points: per voxel, the point nearest the centroid of the
// voxel's points. fusion::VoxelDownsampler keeps the centroid itself, which lies on no surface
// when a voxel holds two (a wall's foot, an edge, a pole's rim); on a ground vehicle such corner
// centroids recur at every scan in the sensor-fixed grid and pull pitch systematically (measured
// on the clear scene: 0.5 deg per 20 s with centroids, noise-free or not). A measured point is
// on a surface whatever the voxel holds.
#include <span>
#include <vector>

#include <Eigen/Core>

#include "fusion/voxel_map_hash.hpp"
#include "sensors/measurements.hpp"

namespace afrlio::fusion {

class NearestToCentroidDownsampler {
 public:
  // Throws std::invalid_argument for a non-positive leaf size.
  explicit NearestToCentroidDownsampler(double leaf_size);
  // Non-finite points are dropped; `out` is overwritten, in order of the voxels' first point.
  void apply(std::span<const Eigen::Vector3d> in, std::vector<Eigen::Vector3d>& out);
  // The same from a scan's points (their x, y, z): no copy of the scan into vectors first.
  void apply(std::span<const sensors::LidarPoint> in, std::vector<Eigen::Vector3d>& out);
  // How many points of the last apply() fell in the leaf that holds p (0 if none); the leaf of
  // output point `hint` (p's own, for an output point) is tried before the hash table.
  std::size_t count_at(const Eigen::Vector3d& p, std::size_t hint = kNoHint) const;
  static constexpr std::size_t kNoHint = ~std::size_t{0};

 private:
  struct Voxel {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
    int best = -1;
    double best_d2 = 0.0;
    std::uint64_t key = 0;
  };
  template <class Point>
  void apply_points(std::span<const Point> in, std::vector<Eigen::Vector3d>& out);

  double inv_leaf_;
  FlatHashMap<std::uint32_t> index_;
  std::vector<Voxel> voxels_;
  std::vector<std::uint32_t> slot_of_point_;
};

}  // namespace afrlio::fusion
