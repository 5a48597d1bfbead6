#include "fusion/odometry_downsample.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace afrlio::fusion {

NearestToCentroidDownsampler::NearestToCentroidDownsampler(double leaf_size) {
  if (!(leaf_size > 0.0) || !std::isfinite(leaf_size)) {
    throw std::invalid_argument("NearestToCentroidDownsampler: leaf_size must be positive, got " +
                                std::to_string(leaf_size) + " m.");
  }
  inv_leaf_ = 1.0 / leaf_size;
}

template <class Point>
void NearestToCentroidDownsampler::apply_points(std::span<const Point> in, std::vector<Eigen::Vector3d>& out) {
  index_.clear();
  voxels_.clear();
  slot_of_point_.assign(in.size(), std::numeric_limits<std::uint32_t>::max());
  for (std::size_t i = 0; i < in.size(); ++i) {
    const auto c = VoxelKey::coords(point_position(in[i]), inv_leaf_);
    if (!c) continue;
    const std::uint64_t key = VoxelKey::pack(*c);
    const auto [slot, inserted] = index_.insert(key, static_cast<std::uint32_t>(voxels_.size()));
    if (inserted) {
      voxels_.emplace_back();
      voxels_.back().key = key;
    }
    Voxel& v = voxels_[*slot];
    v.sum += point_position(in[i]);
    ++v.count;
    slot_of_point_[i] = *slot;
  }
  for (std::size_t i = 0; i < in.size(); ++i) {
    const std::uint32_t s = slot_of_point_[i];
    if (s == std::numeric_limits<std::uint32_t>::max()) continue;
    Voxel& v = voxels_[s];
    const double d2 = (point_position(in[i]) - v.sum / v.count).squaredNorm();
    if (v.best < 0 || d2 < v.best_d2) {
      v.best = static_cast<int>(i);
      v.best_d2 = d2;
    }
  }
  out.clear();
  out.reserve(voxels_.size());
  for (const Voxel& v : voxels_) out.push_back(point_position(in[static_cast<std::size_t>(v.best)]));
}

void NearestToCentroidDownsampler::apply(std::span<const Eigen::Vector3d> in, std::vector<Eigen::Vector3d>& out) {
  apply_points(in, out);
}

void NearestToCentroidDownsampler::apply(std::span<const sensors::LidarPoint> in,
                                         std::vector<Eigen::Vector3d>& out) {
  apply_points(in, out);
}

std::size_t NearestToCentroidDownsampler::count_at(const Eigen::Vector3d& p, std::size_t hint) const {
  const auto leaf = VoxelKey::coords(p, inv_leaf_);
  if (!leaf) return 0;
  const std::uint64_t key = VoxelKey::pack(*leaf);
  if (hint < voxels_.size() && voxels_[hint].key == key) return static_cast<std::size_t>(voxels_[hint].count);
  const std::uint32_t* slot = index_.find(key);
  return slot == nullptr ? 0 : static_cast<std::size_t>(voxels_[*slot].count);
}

}  // namespace afrlio::fusion
