#include "sim/detail/bvh.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace afrlio::sim::detail {
namespace {

constexpr int kBins = 16;
constexpr std::uint32_t kMaxLeaf = 4;   // a leaf never holds more, unless the depth limit forces it
constexpr int kMaxDepth = 60;           // the traversal stack holds 64
constexpr double kTraversalCost = 1.0;  // relative to one primitive test

double half_area(const Eigen::AlignedBox3d& b) {
  if (b.isEmpty()) return 0.0;
  const Eigen::Vector3d d = b.sizes();
  return d.x() * d.y() + d.y() * d.z() + d.z() * d.x();
}

// Rounds a double box outward to float with a margin covering the traversal's float ray.
void store_box(BvhNode& n, const Eigen::AlignedBox3d& b) {
  for (int a = 0; a < 3; ++a) {
    const double pad_lo = 1e-3 + 1e-6 * std::abs(b.min()[a]);
    const double pad_hi = 1e-3 + 1e-6 * std::abs(b.max()[a]);
    n.b[0][a] = std::nextafter(static_cast<float>(b.min()[a] - pad_lo), -INFINITY);
    n.b[1][a] = std::nextafter(static_cast<float>(b.max()[a] + pad_hi), INFINITY);
  }
}

struct Builder {
  std::span<const Eigen::AlignedBox3d> boxes;
  std::vector<Eigen::Vector3d> centroids;
  std::vector<std::uint32_t>& order;
  std::vector<BvhNode>& nodes;

  void build(std::uint32_t node, std::uint32_t first, std::uint32_t count, int depth) {
    Eigen::AlignedBox3d bounds, cbounds;
    for (std::uint32_t i = first; i < first + count; ++i) {
      bounds.extend(boxes[order[i]]);
      cbounds.extend(centroids[order[i]]);
    }
    store_box(nodes[node], bounds);
    const auto make_leaf = [&] {
      nodes[node].first = first;
      nodes[node].count = count;
    };
    if (count <= 1 || depth >= kMaxDepth) return make_leaf();

    // Binned SAH over the centroids, on every axis.
    double best_cost = std::numeric_limits<double>::infinity();
    int best_axis = -1, best_split = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const double lo = cbounds.min()[axis], extent = cbounds.max()[axis] - lo;
      if (!(extent > 0.0)) continue;
      Eigen::AlignedBox3d bin_box[kBins];
      std::uint32_t bin_count[kBins] = {};
      const double scale = kBins / extent;
      for (std::uint32_t i = first; i < first + count; ++i) {
        const int b =
            std::min(kBins - 1, static_cast<int>((centroids[order[i]][axis] - lo) * scale));
        bin_box[b].extend(boxes[order[i]]);
        ++bin_count[b];
      }
      double right_area[kBins];
      std::uint32_t right_count[kBins];
      Eigen::AlignedBox3d acc;
      std::uint32_t n = 0;
      for (int b = kBins - 1; b > 0; --b) {
        acc.extend(bin_box[b]);
        n += bin_count[b];
        right_area[b] = half_area(acc);
        right_count[b] = n;
      }
      acc.setEmpty();
      n = 0;
      for (int split = 1; split < kBins; ++split) {
        acc.extend(bin_box[split - 1]);
        n += bin_count[split - 1];
        if (n == 0 || right_count[split] == 0) continue;
        const double cost = half_area(acc) * n + right_area[split] * right_count[split];
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = axis;
          best_split = split;
        }
      }
    }
    const double leaf_cost = static_cast<double>(count);
    const double parent_area = half_area(bounds);
    const bool split_pays =
        best_axis >= 0 && kTraversalCost + best_cost / std::max(parent_area, 1e-300) < leaf_cost;
    if (!split_pays && count <= kMaxLeaf) return make_leaf();

    std::uint32_t mid = first;
    if (best_axis >= 0) {
      const double lo = cbounds.min()[best_axis];
      const double scale = kBins / (cbounds.max()[best_axis] - lo);
      const auto it = std::partition(
          order.begin() + first, order.begin() + first + count, [&](std::uint32_t p) {
            return std::min(kBins - 1, static_cast<int>((centroids[p][best_axis] - lo) * scale)) <
                   best_split;
          });
      mid = static_cast<std::uint32_t>(it - order.begin());
    }
    if (mid == first || mid == first + count) {
      // All centroids coincide (or the bins could not separate them): split in the middle.
      mid = first + count / 2;
    }
    const auto left = static_cast<std::uint32_t>(nodes.size());
    nodes.emplace_back();
    nodes.emplace_back();
    nodes[node].first = left;
    nodes[node].count = 0;
    build(left, first, mid - first, depth + 1);
    build(left + 1, mid, first + count - mid, depth + 1);
  }
};

}  // namespace

Bvh::Bvh(std::span<const Eigen::AlignedBox3d> boxes) {
  if (boxes.empty()) throw std::invalid_argument("Bvh: no primitives");
  order_.resize(boxes.size());
  std::iota(order_.begin(), order_.end(), 0u);
  nodes_.reserve(2 * boxes.size());
  nodes_.emplace_back();
  Builder b{boxes, {}, order_, nodes_};
  b.centroids.reserve(boxes.size());
  for (const auto& box : boxes) b.centroids.push_back(box.center());
  b.build(0, 0, static_cast<std::uint32_t>(boxes.size()), 0);
}

}  // namespace afrlio::sim::detail
