// The scan's voxel-centroid downsampler (declared in fusion/voxel_map.hpp beside the map whose
// keys and hash it shares).
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "fusion/voxel_map.hpp"

namespace afrlio::fusion {

VoxelDownsampler::VoxelDownsampler(double leaf_size, bool track_spread) : track_spread_(track_spread) {
  if (!(leaf_size > 0.0) || !std::isfinite(leaf_size)) {
    throw std::invalid_argument("VoxelDownsampler: leaf_size must be positive, got " + std::to_string(leaf_size) +
                                " m.");
  }
  inv_leaf_ = 1.0 / leaf_size;
}

template <class Point>
void VoxelDownsampler::apply_points(std::span<const Point> in, std::vector<Eigen::Vector3d>& out) {
  index_.clear();
  sums_.clear();
  keys_.clear();
  moments_.clear();
  spreads_.clear();
  // The leaf each ring's last return went to: a spinning LiDAR's ring meets the same leaf for
  // several firings in a row (0.2 deg apart; 0.5 m leaves), so most returns skip the hash.
  constexpr std::size_t kMemoRings = 128;
  constexpr std::uint64_t kNoKey = ~std::uint64_t{0};  // VoxelKey::pack never gives it
  std::array<std::uint64_t, kMemoRings> memo_key;
  std::array<std::uint32_t, kMemoRings> memo_slot;
  memo_key.fill(kNoKey);
  for (const Point& point : in) {
    const Eigen::Vector3d p = point_position(point);
    const auto leaf = VoxelKey::coords(p, inv_leaf_);
    if (!leaf) continue;
    const std::uint64_t key = VoxelKey::pack(*leaf);
    std::uint32_t slot;
    std::size_t ring = kMemoRings;
    if constexpr (std::is_same_v<Point, sensors::LidarPoint>) ring = point.ring;
    if (ring < kMemoRings && memo_key[ring] == key) {
      slot = memo_slot[ring];
    } else {
      auto [found, inserted] = index_.insert(key, static_cast<std::uint32_t>(sums_.size()));
      slot = *found;
      if (inserted) {
        sums_.emplace_back(Eigen::Vector4d::Zero());
        keys_.push_back(key);
        if (track_spread_) {
          moments_.emplace_back(Eigen::Matrix<double, 9, 1>::Zero());
          moments_.back().head<3>() = p;
        }
      }
      if (ring < kMemoRings) {
        memo_key[ring] = key;
        memo_slot[ring] = slot;
      }
    }
    sums_[slot] += Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
    if (track_spread_) {
      Eigen::Matrix<double, 9, 1>& m = moments_[slot];
      const Eigen::Vector3d d = p - m.head<3>();
      m(3) += d.x() * d.x();
      m(4) += d.x() * d.y();
      m(5) += d.x() * d.z();
      m(6) += d.y() * d.y();
      m(7) += d.y() * d.z();
      m(8) += d.z() * d.z();
    }
  }
  if (track_spread_) {
    // Each leaf's covariance about its first point d = p - p0: E[d d^T] - E[d] E[d]^T.
    spreads_.resize(sums_.size());
    for (std::size_t i = 0; i < sums_.size(); ++i) {
      const Eigen::Matrix<double, 9, 1>& m = moments_[i];
      const double n = sums_[i].w();
      LeafSpread& leaf = spreads_[i];
      leaf.count = static_cast<int>(n);
      const Eigen::Vector3d mean_d = sums_[i].head<3>() / n - m.head<3>();
      leaf.covariance << m(3), m(4), m(5), m(4), m(6), m(7), m(5), m(7), m(8);
      leaf.covariance = leaf.covariance / n - mean_d * mean_d.transpose();
    }
  }
  out.resize(sums_.size());
  for (std::size_t i = 0; i < sums_.size(); ++i) out[i] = sums_[i].head<3>() / sums_[i].w();
}

void VoxelDownsampler::apply(std::span<const Eigen::Vector3d> in, std::vector<Eigen::Vector3d>& out) {
  apply_points(in, out);
}

void VoxelDownsampler::apply(std::span<const sensors::LidarPoint> in, std::vector<Eigen::Vector3d>& out) {
  apply_points(in, out);
}

const VoxelDownsampler::LeafSpread& VoxelDownsampler::spread(std::size_t i) const {
  if (!track_spread_) throw std::logic_error("VoxelDownsampler::spread: constructed without track_spread.");
  if (i >= spreads_.size()) {
    throw std::out_of_range("VoxelDownsampler::spread: output point " + std::to_string(i) + " of " +
                            std::to_string(spreads_.size()) + ".");
  }
  return spreads_[i];
}

const VoxelDownsampler::LeafSpread* VoxelDownsampler::spread_at(const Eigen::Vector3d& p, std::size_t hint) const {
  if (!track_spread_) throw std::logic_error("VoxelDownsampler::spread_at: constructed without track_spread.");
  const auto leaf = VoxelKey::coords(p, inv_leaf_);
  if (!leaf) return nullptr;
  const std::uint64_t key = VoxelKey::pack(*leaf);
  if (hint < keys_.size() && keys_[hint] == key) return &spreads_[hint];
  const std::uint32_t* slot = index_.find(key);
  return slot == nullptr ? nullptr : &spreads_[*slot];
}

std::size_t VoxelDownsampler::count_at(const Eigen::Vector3d& p, std::size_t hint) const {
  const auto leaf = VoxelKey::coords(p, inv_leaf_);
  if (!leaf) return 0;
  const std::uint64_t key = VoxelKey::pack(*leaf);
  if (hint < keys_.size() && keys_[hint] == key) return static_cast<std::size_t>(sums_[hint].w());
  const std::uint32_t* slot = index_.find(key);
  return slot == nullptr ? 0 : static_cast<std::size_t>(sums_[*slot].w());
}

}  // namespace afrlio::fusion
