#include "fusion/voxel_map.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "fusion/detail/sorted_lanes.hpp"

namespace afrlio::fusion {
namespace {

int floor_div(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// The cells a kNN search visits first, per side of its cell's centre the query is on (bit i of
// the index: +1 along axis i, else -1): the 2x2x2 block of the query's cell and its neighbours
// on that side (block), then the other 19 cells of ring 1 in (dx, dy, dz) lexicographic order.
struct RingOneOrder {
  std::array<std::array<std::int8_t, 3>, 8> block{};
  std::array<std::array<std::int8_t, 3>, 19> rest{};
};
constexpr std::array<RingOneOrder, 8> make_ring_one_orders() {
  std::array<RingOneOrder, 8> orders{};
  for (int c = 0; c < 8; ++c) {
    const int side[3] = {(c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1};
    for (int m = 0; m < 8; ++m) {
      for (int i = 0; i < 3; ++i) orders[c].block[m][i] = static_cast<std::int8_t>((m >> i) & 1 ? side[i] : 0);
    }
    int n = 0;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const int d[3] = {dx, dy, dz};
          bool in_block = true;
          for (int i = 0; i < 3; ++i) in_block = in_block && (d[i] == 0 || d[i] == side[i]);
          if (in_block) continue;
          for (int i = 0; i < 3; ++i) orders[c].rest[n][i] = static_cast<std::int8_t>(d[i]);
          ++n;
        }
      }
    }
  }
  return orders;
}
constexpr std::array<RingOneOrder, 8> kRingOneOrders = make_ring_one_orders();

// The smallest float x such that every float d <= b (b > 0, not NaN) has d < x: the next float up
// from the largest float not above b (+inf past the float range).
float float_above(double b) {
  if (!(b < static_cast<double>(std::numeric_limits<float>::max()))) return std::numeric_limits<float>::infinity();
  float f = static_cast<float>(b);  // the nearest; one down if that is above b
  if (static_cast<double>(f) > b) f = std::bit_cast<float>(std::bit_cast<std::uint32_t>(f) - 1u);
  return std::bit_cast<float>(std::bit_cast<std::uint32_t>(f) + 1u);  // FLT_MAX's is +inf
}

}  // namespace

VoxelMap::VoxelMap(const VoxelMapConfig& config) : config_(config) {
  if (!(config.leaf_size > 0.0) || !std::isfinite(config.leaf_size)) {
    throw std::invalid_argument("VoxelMap: leaf_size must be positive, got " +
                                std::to_string(config.leaf_size) + " m.");
  }
  if (config.leaves_per_cell < 1 || config.leaves_per_cell > 4) {
    throw std::invalid_argument("VoxelMap: leaves_per_cell must be 1..4, got " +
                                std::to_string(config.leaves_per_cell) + ".");
  }
  if (!(config.local_half_extent > 0.0) || !(config.region_update_distance >= 0.0)) {
    throw std::invalid_argument("VoxelMap: local_half_extent must be positive and region_update_distance >= 0.");
  }
  n_ = config.leaves_per_cell;
  n_shift_ = std::has_single_bit(static_cast<unsigned>(n_)) ? std::countr_zero(static_cast<unsigned>(n_)) : -1;
  capacity_ = n_ * n_ * n_;
  cell_size_ = config.leaf_size * n_;
  inv_cell_size_ = 1.0 / cell_size_;
  inv_leaf_size_ = 1.0 / config.leaf_size;
  rebuild_presence();
}

std::uint32_t VoxelMap::acquire_cell(const Eigen::Vector3i& coords, std::uint64_t key) {
  std::uint32_t slot;
  if (!free_slots_.empty()) {
    slot = free_slots_.back();
    free_slots_.pop_back();
  } else {
    // The kNN lists a point by its 32-bit index in the pool (fusion/detail/sorted_lanes.hpp).
    if (pool_.size() + static_cast<std::size_t>(capacity_) > static_cast<std::size_t>(INT32_MAX)) {
      throw std::length_error("VoxelMap: the map outgrew 2^31 leaves; shrink local_half_extent.");
    }
    slot = static_cast<std::uint32_t>(cells_.size());
    cells_.emplace_back();
    pool_.resize(pool_.size() + static_cast<std::size_t>(capacity_));
  }
  cells_[slot] = Cell{coords, 0, true};
  const std::size_t table_before = index_.capacity();
  index_.insert(key, CellRef{slot, 0});
  if (index_.capacity() != table_before) {
    rebuild_presence();  // sized with the table: about 16 bits per cell
  } else {
    mark_present(key);
  }
  return slot;
}

void VoxelMap::rebuild_presence() {
  const std::size_t bits = std::max<std::size_t>(8 * index_.capacity(), 64);  // a power of two
  presence_.assign(bits / 64, 0);
  presence_shift_ = 64 - std::countr_zero(bits);
  for (const Cell& cell : cells_) {
    if (cell.in_use) mark_present(VoxelKey::pack(cell.coords));
  }
}

void VoxelMap::release_cell(std::uint32_t slot) {
  Cell& cell = cells_[slot];
  index_.erase(VoxelKey::pack(cell.coords));
  num_points_ -= static_cast<std::size_t>(std::popcount(cell.occupied));
  cell.in_use = false;
  cell.occupied = 0;
  free_slots_.push_back(slot);
}

bool VoxelMap::insert_point(const Eigen::Vector3d& p) {
  const auto leaf = VoxelKey::coords(p, inv_leaf_size_);
  if (!leaf) return false;
  // The floor of leaf / n: an arithmetic shift for the power-of-two cells (three integer divisions
  // were a tenth of an insertion).
  const Eigen::Vector3i cell_coords =
      n_shift_ >= 0 ? Eigen::Vector3i(leaf->x() >> n_shift_, leaf->y() >> n_shift_, leaf->z() >> n_shift_)
                    : Eigen::Vector3i(floor_div(leaf->x(), n_), floor_div(leaf->y(), n_), floor_div(leaf->z(), n_));
  const Eigen::Vector3i local = *leaf - cell_coords * n_;
  const int leaf_index = local.x() + n_ * (local.y() + n_ * local.z());
  const std::uint64_t key = VoxelKey::pack(cell_coords);
  CellRef* ref = index_.find(key);
  if (ref == nullptr) {
    acquire_cell(cell_coords, key);
    ref = index_.find(key);
  }
  Cell& cell = cells_[ref->slot];
  Eigen::Vector3f* base = &pool_[static_cast<std::size_t>(ref->slot) * capacity_];
  const std::uint64_t bit = std::uint64_t{1} << leaf_index;
  // Position of the leaf among the cell's packed points: the occupied leaves below it.
  const int pos = std::popcount(cell.occupied & (bit - 1));
  const Eigen::Vector3f pf = p.cast<float>();
  if ((cell.occupied & bit) == 0) {
    for (int i = static_cast<int>(ref->count); i > pos; --i) base[i] = base[i - 1];
    base[pos] = pf;
    cell.occupied |= bit;
    ++ref->count;
    ++num_points_;
    return true;
  }
  if (config_.keep_first) return false;
  Eigen::Vector3f& stored = base[pos];
  const Eigen::Vector3f centre = ((leaf->cast<double>().array() + 0.5) * config_.leaf_size).matrix().cast<float>();
  if ((pf - centre).squaredNorm() < (stored - centre).squaredNorm()) {
    stored = pf;
    return true;
  }
  return false;
}

std::size_t VoxelMap::insert(std::span<const Eigen::Vector3d> points_world) {
  std::size_t changed = 0;
  for (const Eigen::Vector3d& p : points_world) changed += insert_point(p) ? 1 : 0;
  return changed;
}

std::size_t VoxelMap::insert(std::span<const Eigen::Vector3f> points_world) {
  std::size_t changed = 0;
  for (const Eigen::Vector3f& p : points_world) changed += insert_point(p.cast<double>()) ? 1 : 0;
  return changed;
}

void VoxelMap::knn(const Eigen::Vector3d& query, int k, double max_distance, Neighbours& out) const {
  out.count = 0;
  k = std::min(k, Neighbours::kMax);
  if (k <= 0 || !(max_distance > 0.0) || !query.allFinite()) return;
  const auto centre_cell = VoxelKey::coords(query, inv_cell_size_);
  if (!centre_cell) return;
  const Eigen::Vector3f qf = query.cast<float>();
  const double max_d2 = max_distance * max_distance;
  // The same test on a point's float distance as one comparison: until k are found, d2 <= max_d2
  // (d2 below the next float up from the largest float not above max_d2); then d2 below the k-th.
  const float empty = float_above(max_d2);

  // Distance from the query to the faces of its own cell: ring s >= 1 is at least
  // (s - 1) * cell_size + gap away.
  const Eigen::Vector3d lo = centre_cell->cast<double>() * cell_size_;
  double gap = cell_size_;
  for (int i = 0; i < 3; ++i) gap = std::min({gap, query[i] - lo[i], lo[i] + cell_size_ - query[i]});
  gap = std::max(gap, 0.0);
  // Per axis, the squared distance from the query to the slab of cells at offset o: a cell's
  // squared box distance is the sum over the axes. Tabled for the rings a plane fit reaches.
  constexpr int kTabled = 3;
  auto slab2 = [&](int axis, int o) {
    const double cell_lo = (centre_cell->coeff(axis) + o) * cell_size_;
    const double d = std::max({cell_lo - query[axis], query[axis] - (cell_lo + cell_size_), 0.0});
    return d * d;
  };
  // Offsets -1..1 now; the rest once ring 2 is reached (most searches end at ring 1).
  std::array<std::array<double, 2 * kTabled + 1>, 3> table;
  for (int i = 0; i < 3; ++i) {
    for (int o = -1; o <= 1; ++o) table[i][o + kTabled] = slab2(i, o);
  }
  auto ax = [&](int axis, int o) { return std::abs(o) <= kTabled ? table[axis][o + kTabled] : slab2(axis, o); };
  const double* t0 = table[0].data() + kTabled;  // t0[o]: axis 0 at offset o, |o| <= kTabled
  const double* t1 = table[1].data() + kTabled;
  const double* t2 = table[2].data() + kTabled;
  int side_index = 0;
  for (int i = 0; i < 3; ++i) side_index |= query[i] - lo[i] >= 0.5 * cell_size_ ? (1 << i) : 0;
  const std::uint64_t centre_key = VoxelKey::pack(*centre_cell);

  // The search, for a sorted list of the found (fusion/detail/sorted_lanes.hpp): its points by
  // their index in pool_, ties in the order found, at most k of them within the bound.
  auto search = [&](auto& found) {
    double bound = max_d2;  // squared distance of the k-th found, or max_d2 until k are found
    // Visits the cell of the key, given that its box distance is within the bound. The bound
    // follows the list once per cell, where it is used.
    auto visit_key = [&](std::uint64_t key) {
      if (!maybe_present(key)) return;
      const CellRef* ref = index_.find(key);
      if (ref == nullptr) return;
      const std::size_t first = static_cast<std::size_t>(ref->slot) * capacity_;
      const Eigen::Vector3f* base = &pool_[first];
      for (std::uint32_t i = 0; i < ref->count; ++i) {
        found.offer((base[i] - qf).squaredNorm(), static_cast<std::int32_t>(first + i));
      }
      if (const float kth = found.distance(k - 1); kth < empty) bound = kth;  // k found
    };
    auto visit = [&](int dx, int dy, int dz) { visit_key(VoxelKey::pack(*centre_cell + Eigen::Vector3i(dx, dy, dz))); };
    // Ring 1's keys by addition: each packed field of the centre, c + 2^20 with |c| < 2^20 - 1
    // (VoxelKey::coords), stays within 1..2^21 - 1 by one step either way, so no field carries
    // into the next and the sum is the packed key of the neighbour.
    auto visit_ring_one = [&](const std::array<std::int8_t, 3>& d) {
      const std::int64_t step = std::int64_t{d[0]} + (std::int64_t{d[1]} << 21) + (std::int64_t{d[2]} << 42);
      visit_key(centre_key + static_cast<std::uint64_t>(step));
    };

    // The query's own cell and the 7 neighbours on its side of the cell centre first: they hold
    // the nearest points, so the box test prunes most of the remaining ring-1 cells unlooked-up.
    // Then the rest of ring 1 (the general ring loop's order; its slab and row tests only skip
    // cells whose box test fails, the axis terms being non-negative).
    const RingOneOrder& order = kRingOneOrders[side_index];
    for (const auto& d : order.block) {
      if (t0[d[0]] + t1[d[1]] + t2[d[2]] <= bound) visit_ring_one(d);
    }
    // Every other ring-1 cell lies across a face of the query's cell on the far side of its centre
    // along some axis: none is within reach while all three far faces are out of it.
    auto far_slab = [&](const double* t, int axis) { return t[(side_index >> axis) & 1 ? -1 : 1]; };
    if (std::min({far_slab(t0, 0), far_slab(t1, 1), far_slab(t2, 2)}) <= bound) {
      for (const auto& d : order.rest) {
        if (t0[d[0]] + t1[d[1]] + t2[d[2]] <= bound) visit_ring_one(d);
      }
    }
    for (int s = 2;; ++s) {
      const double ring_min = (s - 1) * cell_size_ + gap;
      if (ring_min * ring_min > bound) break;
      if (s == 2) {
        for (int i = 0; i < 3; ++i) {
          for (int o = 2; o <= kTabled; ++o) {
            table[i][kTabled + o] = slab2(i, o);
            table[i][kTabled - o] = slab2(i, -o);
          }
        }
      }
      for (int dx = -s; dx <= s; ++dx) {
        if (ax(0, dx) > bound) continue;  // the whole slab is out of reach
        for (int dy = -s; dy <= s; ++dy) {
          if (ax(0, dx) + ax(1, dy) > bound) continue;  // the whole row is
          const bool on_shell = std::abs(dx) == s || std::abs(dy) == s;
          const int step = on_shell ? 1 : 2 * s;
          for (int dz = -s; dz <= s; dz += step) {
            if (ax(0, dx) + ax(1, dy) + ax(2, dz) <= bound) visit(dx, dy, dz);
          }
        }
      }
    }
    std::array<float, Neighbours::kMax> d;
    std::array<std::int32_t, Neighbours::kMax> index;
    found.store(d.data(), index.data());
    int n = 0;
    for (; n < k && d[n] < empty; ++n) {
      out.points[n] = pool_[static_cast<std::size_t>(index[n])];
      out.squared_distances[n] = d[n];
    }
    out.count = n;
  };
  // In SSE2 lanes, a candidate without a branch (the plane fits' five and eight in two registers,
  // the degeneracy test's wide sixteen in four).
#if defined(__SSE2__)
  if (k <= 4) {
    voxel_map_detail::SortedLanes<1> found(empty);
    search(found);
  } else if (k <= 8) {
    voxel_map_detail::SortedLanes<2> found(empty);
    search(found);
  } else {
    voxel_map_detail::SortedLanes<4> found(empty);
    search(found);
  }
#else
  voxel_map_detail::SortedList found(empty, k);
  search(found);
#endif
}

std::size_t VoxelMap::remove_outside(const Eigen::Vector3d& center, double half_extent) {
  if (!center.allFinite() || !(half_extent >= 0.0)) {
    throw std::invalid_argument("VoxelMap::remove_outside: the centre must be finite and the half extent >= 0.");
  }
  const std::size_t before = num_points_;
  bool released = false;
  for (std::uint32_t slot = 0; slot < cells_.size(); ++slot) {
    if (!cells_[slot].in_use) continue;
    const Eigen::Vector3d cell_centre = (cells_[slot].coords.cast<double>().array() + 0.5).matrix() * cell_size_;
    if (((cell_centre - center).array().abs() > half_extent).any()) {
      release_cell(slot);
      released = true;
    }
  }
  if (released) rebuild_presence();
  return before - num_points_;
}

std::size_t VoxelMap::update_region(const Eigen::Vector3d& center) {
  if (has_region_ && (center - region_center_).norm() <= config_.region_update_distance) return 0;
  const std::size_t removed = remove_outside(center, config_.local_half_extent);
  has_region_ = true;
  region_center_ = center;
  return removed;
}

std::size_t VoxelMap::memory_bytes() const {
  return index_.memory_bytes() + cells_.capacity() * sizeof(Cell) + pool_.capacity() * sizeof(Eigen::Vector3f) +
         free_slots_.capacity() * sizeof(std::uint32_t) + presence_.capacity() * sizeof(std::uint64_t);
}

std::vector<Eigen::Vector3d> VoxelMap::points() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(num_points_);
  for (std::size_t slot = 0; slot < cells_.size(); ++slot) {
    const int count = cells_[slot].in_use ? std::popcount(cells_[slot].occupied) : 0;
    for (int i = 0; i < count; ++i) out.push_back(pool_[slot * capacity_ + i].cast<double>());
  }
  return out;
}

void VoxelMap::clear() {
  index_.clear();
  cells_.clear();
  pool_.clear();
  free_slots_.clear();
  rebuild_presence();
  num_points_ = 0;
  has_region_ = false;
}

}  // namespace afrlio::fusion
