// Actors: where they are and how fast they move at any time, and rays that see them there.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "sim/actor.hpp"
#include "sim/world.hpp"
#include "world_fixtures.hpp"

namespace afrlio::sim {
namespace {

using testing::make_ray;

ActorConfig walker(bool loop) {
  ActorConfig a;
  a.waypoints = {{0.0, 0.0}, {10.0, 0.0}, {10.0, 5.0}};  // 15 m, with a left turn
  a.speed = 2.0;
  a.loop = loop;
  a.start_time = 1.0;
  return a;
}

TEST(Actor, WaitsThenMovesAtConstantSpeedAndParks) {
  const Actor a(walker(false));
  EXPECT_DOUBLE_EQ(a.path_length(), 15.0);
  auto s = a.at(0.5);  // waiting at the first waypoint
  EXPECT_TRUE(s.position.isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_EQ(s.velocity.norm(), 0.0);
  EXPECT_NEAR(s.yaw, 0.0, 1e-15);
  s = a.at(3.0);  // 4 m along
  EXPECT_NEAR((s.position - Eigen::Vector3d(4, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.velocity - Eigen::Vector3d(2, 0, 0)).norm(), 0.0, 1e-12);
  s = a.at(7.0);  // 12 m along: 2 m up the second leg, facing +y
  EXPECT_NEAR((s.position - Eigen::Vector3d(10, 2, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.velocity - Eigen::Vector3d(0, 2, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.yaw, std::numbers::pi / 2.0, 1e-12);
  s = a.at(100.0);  // parked at the last waypoint
  EXPECT_NEAR((s.position - Eigen::Vector3d(10, 5, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(s.velocity.norm(), 0.0);
  EXPECT_NEAR(s.yaw, std::numbers::pi / 2.0, 1e-12);
}

TEST(Actor, LoopGoesBackAndForth) {
  const Actor a(walker(true));
  // 15 m out in 7.5 s, back in 7.5 s: period 15 s after the start.
  auto s = a.at(1.0 + 7.5 + 1.0);  // 2 m back down the second leg
  EXPECT_NEAR((s.position - Eigen::Vector3d(10, 3, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.velocity - Eigen::Vector3d(0, -2, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.yaw, -std::numbers::pi / 2.0, 1e-12);
  s = a.at(1.0 + 15.0 + 3.0);  // second lap, 6 m out
  EXPECT_NEAR((s.position - Eigen::Vector3d(6, 0, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((s.velocity - Eigen::Vector3d(2, 0, 0)).norm(), 0.0, 1e-12);
  // Velocity is the derivative of position (central difference away from the turns).
  for (const double t : {2.3, 5.1, 9.7, 13.2, 20.4}) {
    const double h = 1e-4;
    const Eigen::Vector3d fd = (a.at(t + h).position - a.at(t - h).position) / (2 * h);
    EXPECT_NEAR((fd - a.at(t).velocity).norm(), 0.0, 1e-6) << t;
  }
}

TEST(Actor, SweptBoundsContainTheActorAtAllTimes) {
  ActorConfig c = walker(true);
  c.size = {4.5, 1.8, 1.5};
  const Actor a(c);
  for (double t = 0.0; t < 40.0; t += 0.37) {
    const auto T = a.at(t).T_world_actor();
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d corner((i & 1 ? 0.5 : -0.5) * c.size.x(),
                                   (i & 2 ? 0.5 : -0.5) * c.size.y(), (i & 4) ? c.size.z() : 0.0);
      EXPECT_TRUE(a.swept_bounds().contains(T * corner)) << t;
    }
  }
}

TEST(Actor, RaysSeeTheActorWhereItIsAtTheRayTime) {
  WorldConfig w;
  ActorConfig car;
  car.shape = ActorShape::kBox;
  car.size = {4.0, 2.0, 1.5};
  car.waypoints = {{-20.0, 10.0}, {20.0, 10.0}};
  car.speed = 5.0;
  w.actors.push_back(car);
  ActorConfig person;
  person.shape = ActorShape::kCylinder;
  person.size = {0.6, 0.6, 1.8};
  person.waypoints = {{0.0, -10.0}, {0.0, -30.0}};
  person.speed = 1.0;
  w.actors.push_back(person);
  const World world(w, WorldOptions{1});
  // The car's centre passes x = 0 at t = 4 s; a ray toward +y at x = 0 sees its near side at
  // y = 9 only while |x_car| <= 2, i.e. t in [3.6, 4.4].
  for (const double t : {3.0, 3.55, 3.65, 4.0, 4.35, 4.45, 5.0}) {
    const auto h = world.cast_one(make_ray({0.0, 0.0, 0.75}, {0, 1, 0}, 100.0, t));
    const bool expect = std::abs(5.0 * t - 20.0) <= 2.0;
    EXPECT_EQ(h.hit, expect) << t;
    if (!expect) continue;
    EXPECT_NEAR(h.range, 9.0, 1e-9);
    EXPECT_TRUE(h.dynamic);
    EXPECT_EQ(h.body_id, world.actor_body_id(0));
    EXPECT_NEAR((h.body_velocity - Eigen::Vector3d(5, 0, 0)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(h.normal.y(), -1.0, 1e-12);
  }
  // The person (cylinder, radius 0.3) walks away along -y: at time t its centre is at
  // y = -10 - t, so a ray from the origin toward -y hits at 9.7 + t.
  for (const double t : {0.0, 2.5, 7.0}) {
    const auto h = world.cast_one(make_ray({0.0, 0.0, 1.0}, {0, -1, 0}, 100.0, t));
    ASSERT_TRUE(h.hit) << t;
    EXPECT_NEAR(h.range, 9.7 + t, 1e-9);
    EXPECT_NEAR((h.body_velocity - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-12);
    EXPECT_EQ(h.body_id, world.actor_body_id(1));
  }
  // Over the person's head (1.8 m) at an angle: cylinder cap.
  const auto cap = world.cast_one(make_ray({0.0, -10.0, 5.0}, {0, 0, -1}, 100.0, 0.0));
  ASSERT_TRUE(cap.hit);
  EXPECT_NEAR(cap.range, 5.0 - 1.8, 1e-12);
  EXPECT_NEAR(cap.normal.z(), 1.0, 1e-12);
}

TEST(Actor, AnActorInFrontOfAWallHidesIt) {
  WorldConfig w;
  BoxConfig wall;
  wall.center = {0.0, 20.0, 2.0};
  wall.size = {40.0, 1.0, 4.0};
  w.boxes.push_back(wall);
  ActorConfig a;
  a.size = {1.0, 1.0, 2.0};
  a.waypoints = {{0.0, 10.0}, {0.0, 30.0}};  // walks into the wall: only in front until y = 19
  a.speed = 1.0;
  w.actors.push_back(a);
  const World world(w, WorldOptions{1});
  auto h = world.cast_one(make_ray({0.0, 0.0, 1.0}, {0, 1, 0}, 100.0, 2.0));
  EXPECT_TRUE(h.dynamic);
  EXPECT_NEAR(h.range, 11.5, 1e-9);
  h = world.cast_one(make_ray({0.0, 0.0, 3.0}, {0, 1, 0}, 100.0, 2.0));  // above its head
  EXPECT_FALSE(h.dynamic);
  EXPECT_NEAR(h.range, 19.5, 1e-9);
  EXPECT_EQ(h.body_velocity.norm(), 0.0);
}

}  // namespace
}  // namespace afrlio::sim
