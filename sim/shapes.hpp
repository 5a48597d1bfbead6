#pragma once
// Exact ray intersections with the analytic solids: an axis-aligned box and a vertical cylinder,
// both in their own frame. Rays are origin + r * direction; the first crossing of the surface
// with r in (r_min, r_max) is returned, with the outward unit normal. A ray that starts inside
// hits the surface where it leaves.
#include <Eigen/Core>

namespace afrlio::sim {

bool intersect_box(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                   const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double r_min, double r_max,
                   double& r, Eigen::Vector3d& normal);

// The cylinder x^2 + y^2 <= radius^2, 0 <= z <= height (side and both caps).
bool intersect_cylinder(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                        double radius, double height, double r_min, double r_max, double& r,
                        Eigen::Vector3d& normal);

}  // namespace afrlio::sim
