#include "sim/shapes.hpp"

#include <cmath>
#include <limits>
#include <utility>

namespace afrlio::sim {

bool intersect_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
                   const Eigen::Vector3d& hi, double r_min, double r_max, double& r,
                   Eigen::Vector3d& normal) {
  // Slab test: the ray is inside the box between the largest entry and the smallest exit.
  double t_near = -std::numeric_limits<double>::infinity();
  double t_far = std::numeric_limits<double>::infinity();
  int axis_near = -1, axis_far = -1;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (o[i] < lo[i] || o[i] > hi[i]) return false;
      continue;
    }
    double t0 = (lo[i] - o[i]) / d[i], t1 = (hi[i] - o[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_near) {
      t_near = t0;
      axis_near = i;
    }
    if (t1 < t_far) {
      t_far = t1;
      axis_far = i;
    }
  }
  if (t_near > t_far) return false;
  const bool outside = t_near > r_min;
  const double t = outside ? t_near : t_far;
  const int axis = outside ? axis_near : axis_far;
  if (axis < 0 || !(t > r_min && t < r_max)) return false;
  normal = Eigen::Vector3d::Zero();
  // Entering through a face: the normal opposes the ray; leaving: it points along the ray.
  normal[axis] = (d[axis] > 0.0) == outside ? -1.0 : 1.0;
  r = t;
  return true;
}

bool intersect_cylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double radius,
                        double height, double r_min, double r_max, double& r,
                        Eigen::Vector3d& normal) {
  double best = r_max;
  bool found = false;
  const double r2 = radius * radius;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 0.0) {
    // |o_xy + t d_xy|^2 = radius^2, with the half-b form for accuracy.
    const double b = o.x() * d.x() + o.y() * d.y();
    const double c = o.x() * o.x() + o.y() * o.y() - r2;
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      // Numerically stable roots: q = -(b + sign(b) sq), t = q / a and c / q.
      const double q = b >= 0.0 ? -(b + sq) : -(b - sq);
      double t0 = q / a, t1 = q != 0.0 ? c / q : t0;
      if (t0 > t1) std::swap(t0, t1);
      for (const double t : {t0, t1}) {
        const double z = o.z() + t * d.z();
        if (t > r_min && t < best && z >= 0.0 && z <= height) {
          best = t;
          normal = Eigen::Vector3d(o.x() + t * d.x(), o.y() + t * d.y(), 0.0) / radius;
          found = true;
          break;
        }
      }
    }
  }
  if (d.z() != 0.0) {
    for (const double zc : {0.0, height}) {
      const double t = (zc - o.z()) / d.z();
      const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
      if (t > r_min && t < best && x * x + y * y <= r2) {
        best = t;
        normal = Eigen::Vector3d(0.0, 0.0, zc == 0.0 ? -1.0 : 1.0);
        found = true;
      }
    }
  }
  if (found) r = best;
  return found;
}

}  // namespace afrlio::sim
