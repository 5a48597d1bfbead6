#include "sim/mesh.hpp"

#include <cmath>
#include <numbers>

namespace afrlio::sim {

void TriangleMesh::append(const TriangleMesh& other) {
  const int base = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles)
    triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

void TriangleMesh::add_quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  const int i = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), {a, b, c, d});
  triangles.push_back({i, i + 1, i + 2});
  triangles.push_back({i, i + 2, i + 3});
}

void TriangleMesh::transform(const Eigen::Isometry3d& T) {
  for (auto& v : vertices) v = T * v;
}

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) box.extend(v);
  return box;
}

TriangleMesh box_mesh(const Eigen::Isometry3d& T_world_box, const Eigen::Vector3d& half_extents) {
  TriangleMesh m;
  const auto corner = [&](int i) {
    return Eigen::Vector3d((i & 1) ? half_extents.x() : -half_extents.x(),
                           (i & 2) ? half_extents.y() : -half_extents.y(),
                           (i & 4) ? half_extents.z() : -half_extents.z());
  };
  // Faces as corner indices in counter-clockwise order seen from outside.
  constexpr int kFaces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : kFaces) m.add_quad(corner(f[0]), corner(f[1]), corner(f[2]), corner(f[3]));
  m.transform(T_world_box);
  return m;
}

TriangleMesh circumscribed_prism(const Eigen::Vector3d& base, double radius, double height,
                                 int segments) {
  TriangleMesh m;
  // Vertices at radius / cos(pi / n): the polygon's edges are tangent to the circle.
  const double r_vertex = radius / std::cos(std::numbers::pi / segments);
  const Eigen::Vector3d top = base + Eigen::Vector3d(0.0, 0.0, height);
  m.vertices.push_back(base);
  m.vertices.push_back(top);
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    const Eigen::Vector3d radial(r_vertex * std::cos(a), r_vertex * std::sin(a), 0.0);
    m.vertices.push_back(base + radial);
    m.vertices.push_back(top + radial);
  }
  for (int i = 0; i < segments; ++i) {
    const int b0 = 2 + 2 * i, t0 = b0 + 1;
    const int b1 = 2 + 2 * ((i + 1) % segments), t1 = b1 + 1;
    m.triangles.push_back({b0, b1, t1});
    m.triangles.push_back({b0, t1, t0});
    m.triangles.push_back({0, b1, b0});
    m.triangles.push_back({1, t0, t1});
  }
  return m;
}

Eigen::Isometry3d yaw_pose(const Eigen::Vector3d& position, double yaw_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ())
                   .toRotationMatrix();
  T.translation() = position;
  return T;
}

}  // namespace afrlio::sim
