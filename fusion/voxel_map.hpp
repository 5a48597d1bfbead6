#pragma once
// The incremental map (iVox-like voxel hash map, Faster-LIO; anchors.md): world points in hash
// cells of leaves_per_cell^3 leaves. Insertion downsamples: at most one point per leaf of
// leaf_size, the one nearest the leaf centre (what FAST-LIO2's map voxel keeps). k-nearest
// neighbours are exact: the cells are searched in rings of growing Chebyshev distance until no
// unsearched cell can hold a closer point. Cells outside a box around the robot are deleted,
// so the memory stays bounded however far it goes. Nothing is ever rebuilt per scan.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "fusion/ieskf_config.hpp"
#include "fusion/voxel_map_hash.hpp"
#include "sensors/measurements.hpp"

namespace afrlio::fusion {

// Result of a k-nearest-neighbour query, nearest first.
struct Neighbours {
  static constexpr int kMax = 16;
  std::array<Eigen::Vector3f, kMax> points;
  std::array<float, kMax> squared_distances;
  int count = 0;
};

class VoxelMap {
 public:
  // Throws std::invalid_argument for a non-positive leaf size or leaves_per_cell outside 1..4.
  explicit VoxelMap(const VoxelMapConfig& config = {});

  // Inserts world points with leaf downsampling; non-finite points are skipped. Returns the number
  // of leaves that received a point (new or a point nearer the leaf centre).
  std::size_t insert(std::span<const Eigen::Vector3d> points_world);
  std::size_t insert(std::span<const Eigen::Vector3f> points_world);

  // The k (<= Neighbours::kMax) stored points nearest to query within max_distance, sorted.
  // A non-finite query returns none.
  void knn(const Eigen::Vector3d& query, int k, double max_distance, Neighbours& out) const;

  // Deletes every cell whose centre is farther than half_extent from center along some axis.
  // Returns the number of points deleted.
  std::size_t remove_outside(const Eigen::Vector3d& center, double half_extent);
  // The robot's region: runs remove_outside(center, local_half_extent) once the centre has moved
  // farther than region_update_distance since the last pass (or on the first call).
  std::size_t update_region(const Eigen::Vector3d& center);

  std::size_t size() const { return num_points_; }
  std::size_t cell_count() const { return index_.size(); }
  std::size_t memory_bytes() const;
  std::vector<Eigen::Vector3d> points() const;  // every stored point (tests, rendering)
  void clear();
  const VoxelMapConfig& config() const { return config_; }

 private:
  struct Cell {
    Eigen::Vector3i coords = Eigen::Vector3i::Zero();
    std::uint64_t occupied = 0;  // bit per leaf
    bool in_use = false;
  };
  // What a kNN query needs of a cell, in its hash entry (one memory access): the cell's points
  // are packed at pool_[slot * capacity_ ...] in leaf order, `count` of them.
  struct CellRef {
    std::uint32_t slot = 0;
    std::uint32_t count = 0;
  };

  bool insert_point(const Eigen::Vector3d& p);
  std::uint32_t acquire_cell(const Eigen::Vector3i& coords, std::uint64_t key);
  void release_cell(std::uint32_t slot);
  // A bit per hash of a cell key, set for every cell in use (stale bits of deleted cells stay
  // until the next rebuild): most empty cells a query looks at are rejected without probing the
  // hash table. Rebuilt when the table grows and after deletions.
  bool maybe_present(std::uint64_t key) const {
    const std::uint64_t h = (key * 0x9E3779B97F4A7C15ull) >> presence_shift_;
    return (presence_[h >> 6] >> (h & 63)) & 1u;
  }
  void mark_present(std::uint64_t key) {
    const std::uint64_t h = (key * 0x9E3779B97F4A7C15ull) >> presence_shift_;
    presence_[h >> 6] |= std::uint64_t{1} << (h & 63);
  }
  void rebuild_presence();

  VoxelMapConfig config_;
  double cell_size_ = 1.0;
  double inv_cell_size_ = 1.0;
  double inv_leaf_size_ = 2.0;
  int n_ = 2;          // leaves per cell edge
  int n_shift_ = 1;    // log2(n_) when n_ is a power of two (a leaf's cell by a shift), else -1
  int capacity_ = 8;   // leaves per cell
  FlatHashMap<CellRef> index_;  // cell key -> slot and point count
  std::vector<Cell> cells_;
  std::vector<Eigen::Vector3f> pool_;  // slot * capacity_ + i: the cell's points, packed in leaf order
  std::vector<std::uint32_t> free_slots_;
  std::vector<std::uint64_t> presence_;
  int presence_shift_ = 64;
  std::size_t num_points_ = 0;
  bool has_region_ = false;
  Eigen::Vector3d region_center_ = Eigen::Vector3d::Zero();
};

// Scan downsampling as FAST-LIO does it (PCL's VoxelGrid): the centroid of the points in each
// leaf, in order of the leaves' first point. Buffers are reused between calls.
class VoxelDownsampler {
 public:
  // The raw points of one leaf: how many, and their covariance (m^2).
  struct LeafSpread {
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    int count = 0;
  };
  // Throws std::invalid_argument for a non-positive leaf size. With track_spread each leaf also
  // keeps its points' second moments (spread()); six sums more a point.
  explicit VoxelDownsampler(double leaf_size, bool track_spread = false);
  // Non-finite points are dropped. `out` is overwritten.
  void apply(std::span<const Eigen::Vector3d> in, std::vector<Eigen::Vector3d>& out);
  // The same from a scan's points (their x, y, z): no copy of the scan into vectors first.
  void apply(std::span<const sensors::LidarPoint> in, std::vector<Eigen::Vector3d>& out);
  // How many points of the last apply() fell in the leaf that holds p (0 if none): the raw
  // returns of an output point's voxel, without a second pass over the input. The leaf of
  // output point `hint` (p's own, for an output point) is tried before the hash table.
  std::size_t count_at(const Eigen::Vector3d& p, std::size_t hint = kNoHint) const;
  static constexpr std::size_t kNoHint = ~std::size_t{0};
  // The points of output point i's leaf in the last apply(). Throws std::logic_error without
  // track_spread and std::out_of_range for i past the output.
  const LeafSpread& spread(std::size_t i) const;
  // The same for the leaf that holds p (nullptr if none; the leaf of output point `hint` first).
  const LeafSpread* spread_at(const Eigen::Vector3d& p, std::size_t hint = kNoHint) const;
  bool tracks_spread() const { return track_spread_; }
  std::size_t output_size() const { return sums_.size(); }  // of the last apply()

 private:
  template <class Point>
  void apply_points(std::span<const Point> in, std::vector<Eigen::Vector3d>& out);

  double inv_leaf_;
  bool track_spread_;
  FlatHashMap<std::uint32_t> index_;
  std::vector<Eigen::Vector4d> sums_;  // xyz sum, count
  std::vector<std::uint64_t> keys_;    // per output: its leaf's key
  // With track_spread, per output: the leaf's first point, then xx xy xz yy yz zz summed about it
  // (a leaf-sized offset: no cancellation at 100 m ranges).
  std::vector<Eigen::Matrix<double, 9, 1>> moments_;
  std::vector<LeafSpread> spreads_;  // per output, from moments_ at the end of apply()
};

}  // namespace afrlio::fusion
