#pragma once
// Every static solid in one bounding volume hierarchy (detail/bvh.hpp) of exact primitives:
// planar triangles (boxes, meshes, tunnels, the ground) intersected in double precision, and
// vertical cylinders intersected analytically. All per-ray state lives on the caller's stack, so
// any number of threads may cast at once. Coincident surfaces (a tunnel's road on the ground)
// tie-break to the lower body id, so an answer never depends on the visiting order.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "sensors/ray.hpp"
#include "sim/detail/bvh.hpp"
#include "sim/mesh.hpp"
#include "sim/scene.hpp"

namespace afrlio::sim::detail {

struct StaticHit {
  double range = 0.0;
  std::int32_t body = -1;
  std::uint16_t material = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, not yet turned toward the origin
};

class StaticGeometry {
 public:
  explicit StaticGeometry(const Scene& scene);

  // The closest hit with range in (kMinRange, max_range). Thread-safe, allocation-free.
  bool cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range,
            StaticHit& hit) const;

  // For drawing: every static surface as triangles (cylinders as 24-sided prisms), world frame,
  // and the body id of each triangle.
  const TriangleMesh& mesh() const { return mesh_; }
  std::span<const std::int32_t> triangle_bodies() const { return mesh_body_; }
  const sensors::Material& material(std::uint16_t index) const { return materials_[index]; }

  // Hits closer than this (m) are ignored, so a ray may start on a surface.
  static constexpr double kMinRange = 1e-6;

  struct Triangle {
    Eigen::Vector3d v0, e1, e2, normal;
    std::int32_t body;
    std::uint16_t material;
  };
  struct Cylinder {
    Eigen::Vector3d base;
    double radius, height;
    std::int32_t body;
    std::uint16_t material;
  };

 private:
  std::uint16_t material_index(const sensors::Material& m);

  TriangleMesh mesh_;
  std::vector<std::int32_t> mesh_body_;
  std::vector<Triangle> tris_;  // in the BVH's leaf order
  std::vector<Cylinder> cylinders_;
  std::vector<std::uint32_t> slots_;  // per BVH slot: a triangle, or kCylinderBit | cylinder
  static constexpr std::uint32_t kCylinderBit = 0x80000000u;
  std::vector<sensors::Material> materials_;
  Bvh bvh_;
};

}  // namespace afrlio::sim::detail
