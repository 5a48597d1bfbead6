#include "sim/actor.hpp"

#include <algorithm>
#include <cmath>

#include "sim/shapes.hpp"

namespace afrlio::sim {

Eigen::Isometry3d ActorState::T_world_actor() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = position;
  return T;
}

Actor::Actor(const ActorConfig& config) : config_(config) {
  for (const auto& p : config.waypoints)
    if (points_.empty() || (p - points_.back()).norm() > 0.0) points_.push_back(p);
  cumulative_.push_back(0.0);
  for (std::size_t i = 1; i < points_.size(); ++i)
    cumulative_.push_back(cumulative_.back() + (points_[i] - points_[i - 1]).norm());
  // The footprint turns with the actor: its half diagonal bounds it in every heading.
  const double reach = 0.5 * (config.shape == ActorShape::kCylinder ? config.size.x()
                                                                    : config.size.head<2>().norm());
  for (const auto& p : points_) {
    swept_.extend(Eigen::Vector3d(p.x() - reach, p.y() - reach, 0.0));
    swept_.extend(Eigen::Vector3d(p.x() + reach, p.y() + reach, config.size.z()));
  }
}

ActorState Actor::at(double t) const {
  const double length = path_length();
  const double travelled = std::max(0.0, t - config_.start_time) * config_.speed;
  double s = 0.0, sign = 1.0;
  bool moving = t >= config_.start_time;
  if (!config_.loop) {
    s = std::min(travelled, length);
    moving = moving && travelled < length;
  } else {
    const double phase = std::fmod(travelled, 2.0 * length);
    s = phase <= length ? phase : 2.0 * length - phase;
    sign = phase < length ? 1.0 : -1.0;
  }
  // The segment that contains s (the one that starts at s when s sits on a waypoint, in the
  // direction of travel).
  const auto n = static_cast<std::ptrdiff_t>(points_.size());
  std::ptrdiff_t seg = 0;
  if (sign > 0.0) {
    seg = std::upper_bound(cumulative_.begin(), cumulative_.end(), s) - cumulative_.begin() - 1;
  } else {
    seg = std::lower_bound(cumulative_.begin(), cumulative_.end(), s) - cumulative_.begin() - 1;
  }
  seg = std::clamp<std::ptrdiff_t>(seg, 0, n - 2);
  const Eigen::Vector2d a = points_[seg], b = points_[seg + 1];
  const double seg_len = cumulative_[seg + 1] - cumulative_[seg];
  const Eigen::Vector2d dir = (b - a) / seg_len;
  const Eigen::Vector2d p = a + dir * std::clamp(s - cumulative_[seg], 0.0, seg_len);

  ActorState state;
  state.position = Eigen::Vector3d(p.x(), p.y(), 0.0);
  state.heading = sign * dir;
  state.yaw = std::atan2(state.heading.y(), state.heading.x());
  if (moving) state.velocity = Eigen::Vector3d(dir.x(), dir.y(), 0.0) * (sign * config_.speed);
  return state;
}

bool Actor::intersect(const ActorState& state, const Eigen::Vector3d& origin,
                      const Eigen::Vector3d& direction, double r_min, double r_max, double& r,
                      Eigen::Vector3d& normal) const {
  // Into the actor frame (rotation about z by yaw, origin at the footprint centre).
  const double c = state.heading.x(), s = state.heading.y();
  const Eigen::Vector3d rel = origin - state.position;
  const Eigen::Vector3d o(c * rel.x() + s * rel.y(), -s * rel.x() + c * rel.y(), rel.z());
  const Eigen::Vector3d d(c * direction.x() + s * direction.y(),
                          -s * direction.x() + c * direction.y(), direction.z());
  const Eigen::Vector3d& size = config_.size;
  Eigen::Vector3d n_local;
  const bool found =
      config_.shape == ActorShape::kBox
          ? intersect_box(o, d, Eigen::Vector3d(-0.5 * size.x(), -0.5 * size.y(), 0.0),
                          Eigen::Vector3d(0.5 * size.x(), 0.5 * size.y(), size.z()), r_min, r_max,
                          r, n_local)
          : intersect_cylinder(o, d, 0.5 * size.x(), size.z(), r_min, r_max, r, n_local);
  if (!found) return false;
  normal = Eigen::Vector3d(c * n_local.x() - s * n_local.y(), s * n_local.x() + c * n_local.y(),
                           n_local.z());
  return true;
}

}  // namespace afrlio::sim
