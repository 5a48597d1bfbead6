#pragma once
// A bounding volume hierarchy over primitives given by their boxes: binned surface-area-heuristic
// build, 32-byte nodes, and a front-to-back traversal that skips every subtree beyond the closest
// hit found so far. Read-only after the build, so any number of threads may traverse it at once.
// Node boxes are single precision, widened outward so that no ray that touches a primitive in
// double precision is ever culled.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace afrlio::sim::detail {

struct BvhNode {
  float b[2][3];        // the box: b[0] = min corner, b[1] = max corner
  std::uint32_t first;  // leaf: first primitive (in order()); inner: the left child (right = +1)
  std::uint32_t count;  // primitives in a leaf; 0 for an inner node
};
static_assert(sizeof(BvhNode) == 32);

class Bvh {
 public:
  Bvh() = default;
  // Builds over the primitives' boxes (at least one).
  explicit Bvh(std::span<const Eigen::AlignedBox3d> boxes);

  // Primitive indices in leaf order: a leaf covers order()[first .. first + count).
  std::span<const std::uint32_t> order() const { return order_; }
  std::span<const BvhNode> nodes() const { return nodes_; }

  // Calls hit(slot, t_max) for every slot (a position in order(), so that callers can keep their
  // primitives in leaf order) whose leaf box the ray origin + t * direction reaches with t in
  // [0, t_max]; hit() returns the (possibly shortened) t_max, e.g. the range of a new closest
  // hit plus a tie margin. Subtrees are visited nearest first; a stacked subtree whose entry lies
  // beyond the shortened t_max is dropped.
  template <typename Hit>
  void traverse(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max,
                Hit&& hit) const;

 private:
  std::vector<BvhNode> nodes_;
  std::vector<std::uint32_t> order_;
};

namespace bvh_impl {

struct RayF {
  float o[3], inv[3];
  int near[3];  // per axis: which corner of a box the ray meets first (0: min, 1: max)
};

// Entry distance of the ray into the node's box, or +infinity when it misses within [0, t_max].
// Branch-free slab test; zero direction components use a huge finite inverse (no 0 * inf NaN).
inline float entry(const BvhNode& n, const RayF& r, float t_max) {
  const float x0 = (n.b[r.near[0]][0] - r.o[0]) * r.inv[0];
  const float x1 = (n.b[1 - r.near[0]][0] - r.o[0]) * r.inv[0];
  const float y0 = (n.b[r.near[1]][1] - r.o[1]) * r.inv[1];
  const float y1 = (n.b[1 - r.near[1]][1] - r.o[1]) * r.inv[1];
  const float z0 = (n.b[r.near[2]][2] - r.o[2]) * r.inv[2];
  const float z1 = (n.b[1 - r.near[2]][2] - r.o[2]) * r.inv[2];
  const float t0 = std::max(std::max(x0, y0), std::max(z0, 0.0f));
  const float t1 = std::min(std::min(x1, y1), std::min(z1, t_max));
  return t0 <= t1 ? t0 : std::numeric_limits<float>::infinity();
}

}  // namespace bvh_impl

template <typename Hit>
void Bvh::traverse(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max,
                   Hit&& hit) const {
  if (nodes_.empty()) return;
  bvh_impl::RayF r;
  for (int a = 0; a < 3; ++a) {
    r.o[a] = static_cast<float>(origin[a]);
    const double d = direction[a];
    // |d| below 1e-30 counts as parallel to the slab: the test then depends only on the
    // origin's side (an origin exactly on a face counts as inside, never culled).
    r.inv[a] =
        std::abs(d) > 1e-30 ? static_cast<float>(1.0 / d) : (std::signbit(d) ? -1e30f : 1e30f);
    r.near[a] = r.inv[a] < 0.0f ? 1 : 0;
  }
  // Float rounding of the ray's own parameters is covered by the nodes' outward margin
  // (bvh.cpp); t_max is widened likewise.
  float tf = static_cast<float>(t_max) * (1.0f + 1e-6f) + 1e-4f;
  struct Pending {
    std::uint32_t node;
    float entry;
  };
  Pending stack[64];
  int sp = 0;
  if (bvh_impl::entry(nodes_[0], r, tf) == std::numeric_limits<float>::infinity()) return;
  std::uint32_t node = 0;
  for (;;) {
    const BvhNode& n = nodes_[node];
    if (n.count > 0) {
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i) {
        const double shortened = hit(i, t_max);
        if (shortened < t_max) {
          t_max = shortened;
          tf = static_cast<float>(t_max) * (1.0f + 1e-6f) + 1e-4f;
        }
      }
    } else {
      const float t_left = bvh_impl::entry(nodes_[n.first], r, tf);
      const float t_right = bvh_impl::entry(nodes_[n.first + 1], r, tf);
      const bool left_hit = t_left != std::numeric_limits<float>::infinity();
      const bool right_hit = t_right != std::numeric_limits<float>::infinity();
      if (left_hit && right_hit) {
        const bool left_first = t_left <= t_right;
        stack[sp++] = left_first ? Pending{n.first + 1, t_right} : Pending{n.first, t_left};
        node = left_first ? n.first : n.first + 1;
        continue;
      }
      if (left_hit || right_hit) {
        node = left_hit ? n.first : n.first + 1;
        continue;
      }
    }
    // Pop the next subtree that can still hold something closer than t_max.
    for (;;) {
      if (sp == 0) return;
      --sp;
      if (stack[sp].entry <= tf) break;
    }
    node = stack[sp].node;
  }
}

}  // namespace afrlio::sim::detail
