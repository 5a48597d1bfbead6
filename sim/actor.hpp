#pragma once
// Actors: kinematic bodies (people, cars) that stand on the ground and move along a polyline at
// constant speed, facing along it. They wait at the first waypoint until start_time, then either
// park at the last waypoint or, with `loop`, go back and forth (ping-pong). Turns at waypoints
// are instantaneous, so an actor's velocity is a pure translation.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/config.hpp"

namespace afrlio::sim {

struct ActorState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centre of the footprint, z = 0
  double yaw = 0.0;                                    // rad, heading (body x) from world x
  Eigen::Vector2d heading = Eigen::Vector2d::UnitX();  // (cos yaw, sin yaw)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // world frame, m/s

  Eigen::Isometry3d T_world_actor() const;
};

class Actor {
 public:
  // `config` must be valid (validate_world); waypoints that repeat the previous one are dropped.
  explicit Actor(const ActorConfig& config);

  ActorState at(double t) const;
  double path_length() const { return cumulative_.back(); }
  // A box that contains the actor at every time (for cheap ray culling).
  const Eigen::AlignedBox3d& swept_bounds() const { return swept_; }
  const ActorConfig& config() const { return config_; }

  // The first crossing of the actor's surface by origin + r * direction with r in (r_min, r_max)
  // when the actor is in `state`; writes r and the outward unit normal (world frame).
  bool intersect(const ActorState& state, const Eigen::Vector3d& origin,
                 const Eigen::Vector3d& direction, double r_min, double r_max, double& r,
                 Eigen::Vector3d& normal) const;

 private:
  ActorConfig config_;
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> cumulative_;  // path length at each point
  Eigen::AlignedBox3d swept_;
};

}  // namespace afrlio::sim
