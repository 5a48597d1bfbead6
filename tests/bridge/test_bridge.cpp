// The bridge: one time-ordered stream, every sensor at its own rate, deterministic per seed,
// and the simulator's degradation truth where the scene is degraded.
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "sim/bridge.hpp"
#include "sim/trajectory.hpp"
#include "sim/world.hpp"

namespace {

using namespace afrlio;

sim::WorldConfig street() {
  sim::WorldConfig w;
  w.ground.size = {200.0, 100.0};
  for (int i = 0; i < 6; ++i) {
    sim::BoxConfig b;
    b.center = {10.0 + 15.0 * i, (i % 2 ? 9.0 : -9.0), 3.0};
    b.size = {6.0, 4.0, 6.0};
    b.yaw_deg = 10.0 * i;
    w.boxes.push_back(b);
  }
  return w;
}

sim::TrajectoryConfig drive() {
  sim::TrajectoryConfig t;
  t.waypoints = {{0.0, 0.0}, {60.0, 0.0}};
  t.speed = 3.0;
  t.start_wait = 1.0;
  return t;
}

struct Counts {
  std::map<sim::SensorKind, int> n;
  double last_t = -1.0;
  bool ordered = true;
};

Counts run(std::uint64_t seed, double duration, std::vector<double>* lidar_x = nullptr) {
  const sim::World world(street());
  const sim::Trajectory traj(drive());
  sensors::SensorsConfig s;
  sim::Bridge bridge(world, traj, s, seed, duration);
  sim::SensorEvent e;
  Counts c;
  while (bridge.next(e)) {
    ++c.n[e.kind];
    if (e.t < c.last_t) c.ordered = false;
    c.last_t = e.t;
    if (e.kind == sim::SensorKind::kLidar && lidar_x) {
      double sum = 0.0;
      for (const auto& p : e.lidar.points) sum += p.x;
      lidar_x->push_back(sum);
    }
  }
  return c;
}

}  // namespace

TEST(Bridge, StreamIsTimeOrderedAtEachSensorsRate) {
  const auto c = run(3, 2.0);
  EXPECT_TRUE(c.ordered);
  EXPECT_LE(c.last_t, 2.0);
  EXPECT_EQ(c.n.at(sim::SensorKind::kImu), 400);   // 200 Hz, stamps 1/200 .. 2.0
  EXPECT_NEAR(c.n.at(sim::SensorKind::kLidar), 20, 1);  // 10 Hz, complete at each scan's end
  EXPECT_NEAR(c.n.at(sim::SensorKind::kRadar), 20, 1);
  EXPECT_NEAR(c.n.at(sim::SensorKind::kGnss), 10, 1);
}

TEST(Bridge, SameSeedSameBitsOtherSeedOtherNoise) {
  std::vector<double> a, b, c;
  run(5, 1.0, &a);
  run(5, 1.0, &b);
  run(6, 1.0, &c);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Bridge, PlainTunnelIsGeometricallyDegenerateOpenStreetIsNot) {
  sim::WorldConfig w;
  w.ground.size = {400.0, 100.0};
  sim::TunnelConfig tunnel;
  tunnel.from = {-50.0, 0.0};
  tunnel.to = {250.0, 0.0};
  w.tunnels.push_back(tunnel);
  const sim::World world(w);
  const sim::Trajectory traj(drive());
  sim::Bridge bridge(world, traj, sensors::SensorsConfig{}, 1, 1.0);
  sim::SensorEvent e;
  int scans = 0, degenerate = 0;
  while (bridge.next(e)) {
    if (e.kind != sim::SensorKind::kLidar) continue;
    ++scans;
    degenerate += e.lidar_degradation.geometry;
    // The unconstrained direction is the tunnel's axis.
    EXPECT_GT(std::abs(e.lidar_degradation.weakest_direction.x()), 0.99);
  }
  EXPECT_GT(scans, 5);
  EXPECT_EQ(degenerate, scans);

  const sim::World open(street());
  sim::Bridge b2(open, traj, sensors::SensorsConfig{}, 1, 1.0);
  int healthy = 0, total = 0;
  while (b2.next(e)) {
    if (e.kind != sim::SensorKind::kLidar) continue;
    ++total;
    healthy += !e.lidar_degradation.degraded;
  }
  EXPECT_EQ(healthy, total);
}

TEST(Bridge, DenseSmokeRemovesMostReturns) {
  sim::WorldConfig w = street();
  sim::SmokeConfig smoke;
  smoke.center = {0.0, 0.0, 3.0};
  smoke.size = {80.0, 80.0, 10.0};
  smoke.extinction = 1.0;
  smoke.fade = 0.0;
  w.smoke.push_back(smoke);
  const sim::World world(w);
  const sim::Trajectory traj(drive());
  sim::Bridge bridge(world, traj, sensors::SensorsConfig{}, 1, 1.0);
  sim::SensorEvent e;
  int scans = 0, smoky = 0;
  while (bridge.next(e)) {
    if (e.kind != sim::SensorKind::kLidar) continue;
    ++scans;
    smoky += e.lidar_degradation.smoke;
    EXPECT_LT(e.lidar_degradation.solid_returns, e.lidar_degradation.potential_returns / 2);
  }
  EXPECT_GT(scans, 5);
  EXPECT_EQ(smoky, scans);
}
