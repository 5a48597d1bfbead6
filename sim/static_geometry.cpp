#include "sim/detail/static_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/shapes.hpp"

namespace afrlio::sim::detail {
namespace {

// Barycentric tolerance, so that a ray through a shared edge hits one of the two triangles.
constexpr double kEdgeTolerance = 1e-9;
// Hits closer together than this (m) are on the same surface: the lower body id wins.
constexpr double kTieRange = 1e-9;
constexpr int kCylinderDrawSegments = 24;

// Moeller-Trumbore in double precision; r in (kMinRange, r_max].
bool intersect_triangle(const StaticGeometry::Triangle& tri, const Eigen::Vector3d& o,
                        const Eigen::Vector3d& d, double r_max, double& r) {
  const Eigen::Vector3d p = d.cross(tri.e2);
  const double det = tri.e1.dot(p);
  if (det == 0.0) return false;  // the ray runs in the triangle's plane
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = o - tri.v0;
  const double u = s.dot(p) * inv;
  if (u < -kEdgeTolerance || u > 1.0 + kEdgeTolerance) return false;
  const Eigen::Vector3d q = s.cross(tri.e1);
  const double v = d.dot(q) * inv;
  if (v < -kEdgeTolerance || u + v > 1.0 + kEdgeTolerance) return false;
  r = tri.e2.dot(q) * inv;
  return r > StaticGeometry::kMinRange && r <= r_max;
}

}  // namespace

std::uint16_t StaticGeometry::material_index(const sensors::Material& m) {
  for (std::size_t i = 0; i < materials_.size(); ++i)
    if (materials_[i].reflectivity == m.reflectivity && materials_[i].rcs_per_m2 == m.rcs_per_m2 &&
        materials_[i].specular == m.specular)
      return static_cast<std::uint16_t>(i);
  if (materials_.size() >= 65535) throw std::invalid_argument("world: more than 65535 materials");
  materials_.push_back(m);
  return static_cast<std::uint16_t>(materials_.size() - 1);
}

StaticGeometry::StaticGeometry(const Scene& scene) {
  const auto add_triangles = [&](const TriangleMesh& m, std::int32_t body,
                                 const sensors::Material& mat) {
    const std::uint16_t mi = material_index(mat);
    for (const auto& t : m.triangles) {
      Triangle tri;
      tri.v0 = m.vertices[t[0]];
      tri.e1 = m.vertices[t[1]] - tri.v0;
      tri.e2 = m.vertices[t[2]] - tri.v0;
      tri.normal = tri.e1.cross(tri.e2).normalized();
      tri.body = body;
      tri.material = mi;
      tris_.push_back(tri);
    }
  };
  const auto draw = [&](const TriangleMesh& m, std::int32_t body) {
    mesh_.append(m);
    mesh_body_.insert(mesh_body_.end(), m.triangles.size(), body);
  };
  for (const auto& b : scene.boxes) {
    const TriangleMesh m = box_mesh(b.T_world_box, b.half_extents);
    add_triangles(m, b.body_id, b.material);
    draw(m, b.body_id);
  }
  for (const auto& m : scene.meshes) {
    add_triangles(m.mesh, m.body_id, m.material);
    draw(m.mesh, m.body_id);
  }
  for (const auto& c : scene.cylinders) {
    cylinders_.push_back({c.base, c.radius, c.height, c.body_id, material_index(c.material)});
    draw(circumscribed_prism(c.base, c.radius, c.height, kCylinderDrawSegments), c.body_id);
  }

  std::vector<Eigen::AlignedBox3d> boxes;
  boxes.reserve(tris_.size() + cylinders_.size());
  for (const auto& t : tris_) {
    Eigen::AlignedBox3d b(t.v0);
    b.extend(t.v0 + t.e1);
    b.extend(t.v0 + t.e2);
    boxes.push_back(b);
  }
  for (const auto& c : cylinders_)
    boxes.emplace_back(c.base - Eigen::Vector3d(c.radius, c.radius, 0.0),
                       c.base + Eigen::Vector3d(c.radius, c.radius, c.height));
  bvh_ = Bvh(boxes);
  // Triangles in leaf order, so a leaf's triangles sit side by side in memory.
  const auto n_tris = static_cast<std::uint32_t>(tris_.size());
  std::vector<Triangle> ordered;
  ordered.reserve(tris_.size());
  for (const std::uint32_t p : bvh_.order()) {
    if (p < n_tris) {
      slots_.push_back(static_cast<std::uint32_t>(ordered.size()));
      ordered.push_back(tris_[p]);
    } else {
      slots_.push_back(kCylinderBit | (p - n_tris));
    }
  }
  tris_ = std::move(ordered);
}

bool StaticGeometry::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                          double max_range, StaticHit& hit) const {
  double best = max_range;
  std::int32_t best_body = -1;
  std::uint16_t best_material = 0;
  Eigen::Vector3d best_normal = Eigen::Vector3d::Zero();
  // Keeps r when it is closer, or ties (within kTieRange) with a lower body id.
  const auto offer = [&](double r, std::int32_t body, std::uint16_t material,
                         const Eigen::Vector3d& normal) {
    if (best_body >= 0) {
      if (r > best + kTieRange) return;
      if (r >= best - kTieRange && body >= best_body) return;
    }
    best = r;
    best_body = body;
    best_material = material;
    best_normal = normal;
  };
  bvh_.traverse(origin, direction, max_range, [&](std::uint32_t slot, double) {
    const double limit = best_body >= 0 ? std::min(best + kTieRange, max_range) : max_range;
    double r = 0.0;
    const std::uint32_t prim = slots_[slot];
    if (!(prim & kCylinderBit)) {
      const Triangle& tri = tris_[prim];
      if (intersect_triangle(tri, origin, direction, limit, r))
        offer(r, tri.body, tri.material, tri.normal);
    } else {
      const Cylinder& c = cylinders_[prim & ~kCylinderBit];
      Eigen::Vector3d n;
      if (intersect_cylinder(origin - c.base, direction, c.radius, c.height, kMinRange,
                             std::nextafter(limit, INFINITY), r, n))
        offer(r, c.body, c.material, n);
    }
    return best_body >= 0 ? std::min(best + kTieRange, max_range) : max_range;
  });
  if (best_body < 0) return false;
  hit.range = best;
  hit.body = best_body;
  hit.material = best_material;
  hit.normal = best_normal;
  return true;
}

}  // namespace afrlio::sim::detail
