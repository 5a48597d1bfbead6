#pragma once
// Triangulation of one planar polygon (an OBJ face) by ear clipping.
#include <array>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace afrlio::sim {

// Triangulates the simple polygon `points` (in order around the rim, convex or concave, in 3D
// but planar) into triangles of indices into `points`, appended to `out`. Triangles of zero area
// are not emitted. Returns the polygon's area (0 for a degenerate polygon).
double triangulate_polygon(std::span<const Eigen::Vector3d> points,
                           std::vector<std::array<int, 3>>& out);

}  // namespace afrlio::sim
