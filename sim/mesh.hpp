#pragma once
// An indexed triangle mesh in double precision: what OBJ files load into, what static geometry is
// baked into and what a renderer can draw.
#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace afrlio::sim {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;  // indices into vertices, counter-clockwise

  bool empty() const { return triangles.empty(); }
  // Appends `other`, re-indexing its triangles.
  void append(const TriangleMesh& other);
  // Adds the quad a-b-c-d (in order around its rim) as two triangles.
  void add_quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                const Eigen::Vector3d& d);
  // Applies T to every vertex.
  void transform(const Eigen::Isometry3d& T);
  Eigen::AlignedBox3d bounds() const;
};

// The 12 triangles of a box with the given half extents, transformed by T_world_box.
TriangleMesh box_mesh(const Eigen::Isometry3d& T_world_box, const Eigen::Vector3d& half_extents);

// A vertical prism with `segments` sides that circumscribes the cylinder of `radius` whose base
// centre is `base` (its polygon contains the circle, so every ray that hits the cylinder crosses
// it), capped top and bottom.
TriangleMesh circumscribed_prism(const Eigen::Vector3d& base, double radius, double height,
                                 int segments);

// A rotation about the world z axis (yaw, degrees) followed by a translation.
Eigen::Isometry3d yaw_pose(const Eigen::Vector3d& position, double yaw_deg);

}  // namespace afrlio::sim
