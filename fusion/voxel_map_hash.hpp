#pragma once
// Voxel keys and a small open-addressing hash map (linear probing, backward-shift deletion) used
// by the voxel map and the scan downsamplers. A std::unordered_map lookup costs several times more
// and the map does tens of thousands of lookups per scan.
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "sensors/measurements.hpp"

namespace afrlio::fusion {

// Integer voxel coordinates packed into 64 bits: 21 bits per axis, |coordinate| < 2^20.
struct VoxelKey {
  static constexpr std::int64_t kLimit = (std::int64_t{1} << 20) - 1;

  // floor(p / size) per axis; nullopt if p is not finite or outside the packable range.
  static std::optional<Eigen::Vector3i> coords(const Eigen::Vector3d& p, double inv_size) {
    Eigen::Vector3i c;
    for (int i = 0; i < 3; ++i) {
      // std::floor without SSE4.1 is a library call, and this runs for every scan point and
      // every kNN query: truncation, one down for a negative non-integer. |floor(x)| < kLimit
      // exactly when 1 - kLimit <= x < kLimit (tested first: also NaN, and the cast is in range).
      const double x = p[i] * inv_size;
      if (!(x >= 1.0 - static_cast<double>(kLimit) && x < static_cast<double>(kLimit))) return std::nullopt;
      int v = static_cast<int>(x);
      if (static_cast<double>(v) > x) --v;
      c[i] = v;
    }
    return c;
  }
  static std::uint64_t pack(const Eigen::Vector3i& c) {
    auto part = [](int v) { return static_cast<std::uint64_t>(v + (std::int64_t{1} << 20)) & 0x1FFFFFull; };
    return part(c.x()) | (part(c.y()) << 21) | (part(c.z()) << 42);
  }
};

// The position of a point the downsamplers take, in double (a float's conversion is exact).
inline const Eigen::Vector3d& point_position(const Eigen::Vector3d& p) { return p; }
inline Eigen::Vector3d point_position(const sensors::LidarPoint& p) { return Eigen::Vector3d(p.x, p.y, p.z); }

template <class Value>
class FlatHashMap {
 public:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // never a packed key (bit 63 unused)

  FlatHashMap() { rehash(16); }

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return table_.size(); }
  std::size_t memory_bytes() const { return table_.capacity() * sizeof(Entry); }

  const Value* find(std::uint64_t key) const {
    for (std::size_t i = slot(key);; i = (i + 1) & mask_) {
      const Entry& e = table_[i];
      if (e.key == key) return &e.value;
      if (e.key == kEmpty) return nullptr;
    }
  }
  Value* find(std::uint64_t key) {
    return const_cast<Value*>(static_cast<const FlatHashMap*>(this)->find(key));
  }

  // Inserts key -> value if absent. Returns the stored value and whether it was inserted.
  std::pair<Value*, bool> insert(std::uint64_t key, const Value& value) {
    if (2 * (size_ + 1) > table_.size()) rehash(2 * table_.size());
    std::size_t i = slot(key);
    for (;; i = (i + 1) & mask_) {
      Entry& e = table_[i];
      if (e.key == key) return {&e.value, false};
      if (e.key == kEmpty) break;
    }
    table_[i] = Entry{key, value};
    ++size_;
    return {&table_[i].value, true};
  }

  bool erase(std::uint64_t key) {
    std::size_t i = slot(key);
    for (;; i = (i + 1) & mask_) {
      if (table_[i].key == key) break;
      if (table_[i].key == kEmpty) return false;
    }
    // Backward-shift deletion: move later entries of the probe run into the hole.
    std::size_t hole = i;
    for (std::size_t j = (i + 1) & mask_; table_[j].key != kEmpty; j = (j + 1) & mask_) {
      const std::size_t home = slot(table_[j].key);
      // Move j into the hole if its home is not cyclically in (hole, j].
      const bool home_in_range = hole <= j ? (hole < home && home <= j) : (hole < home || home <= j);
      if (!home_in_range) {
        table_[hole] = table_[j];
        hole = j;
      }
    }
    table_[hole].key = kEmpty;
    --size_;
    return true;
  }

  void clear() {
    for (Entry& e : table_) e.key = kEmpty;
    size_ = 0;
  }

 private:
  struct Entry {
    std::uint64_t key = kEmpty;
    Value value{};
  };

  std::size_t slot(std::uint64_t key) const {
    std::uint64_t x = key;  // MurmurHash3's finaliser: every key bit reaches the low bits
    x ^= x >> 33;
    x *= 0xFF51AFD7ED558CCDull;
    x ^= x >> 33;
    return static_cast<std::size_t>(x) & mask_;
  }

  void rehash(std::size_t new_capacity) {
    std::vector<Entry> old = std::move(table_);
    table_.assign(new_capacity, Entry{});
    mask_ = new_capacity - 1;
    size_ = 0;
    for (const Entry& e : old) {
      if (e.key != kEmpty) insert(e.key, e.value);
    }
  }

  std::vector<Entry> table_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace afrlio::fusion
