// The VLP-16 model in the real simulated world (issue 4): in the smoke field of smoke_field.yaml
// the hard returns fall and smoke-labelled backscatter appears; in clear air the asphalt ground
// is seen by the rings that reach it, and a diffuse wall of asphalt's reflectivity is seen far.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "sensors/vlp16_model.hpp"
#include "sim/bridge.hpp"
#include "tools/scenario/simulation.hpp"
#include "tests/sensors_world/world_run.hpp"

namespace {

using namespace afrlio;

// First time the body's x reaches `x` (the trajectories of these scenarios drive along +x).
double time_at_x(const sim::Trajectory& traj, double x) {
  double lo = 0.0, hi = traj.duration();
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (traj.at(mid).p_world_body.x() < x ? lo : hi) = mid;
  }
  return hi;
}

struct Counts {
  long rays = 0, hard = 0, smoke = 0;
};

Counts scans_at(const tools::Simulation& s, double t0, int n, std::uint64_t seed) {
  sensors::Rng rng(seed);
  sensors::Vlp16Model model(s.scenario.sensors.lidar, rng);
  const auto rig = sim::SensorRig::from(s.scenario.sensors);
  Counts c;
  sensors::LidarScanTruth truth;
  for (int k = 0; k < n; ++k) {
    const auto scan = model.scan(t0 + 0.1 * k, *s.trajectory, rig.T_body_lidar, *s.world, &truth);
    c.rays += static_cast<long>(model.rays_per_scan());
    for (const auto& p : truth.points) (p.label == sensors::LidarLabel::kSmoke ? c.smoke : c.hard)++;
  }
  return c;
}

TEST(LidarWorld, SmokeFieldCutsReturnsAndBackscatters) {
  // smoke_field.yaml: smoke x = 50..100 m (visible extinction 0.6 1/m, 0.3 1/m at 905 nm).
  const auto s = tools::load_simulation(worldtest::scenario_path("smoke_field.yaml"), 17);
  const Counts clear = scans_at(s, time_at_x(*s.trajectory, 20.0), 5, 1);
  const Counts smoke = scans_at(s, time_at_x(*s.trajectory, 75.0), 5, 2);
  std::printf("smoke_field seed 17, 5 scans each: clear x=20 m: %.1f%% hard, %.2f%% smoke; in "
              "smoke x=75 m: %.1f%% hard, %.1f%% smoke (of %ld rays)\n",
              100.0 * clear.hard / clear.rays, 100.0 * clear.smoke / clear.rays,
              100.0 * smoke.hard / smoke.rays, 100.0 * smoke.smoke / smoke.rays, smoke.rays);
  EXPECT_EQ(clear.smoke, 0);
  // Optical depth 0.3 1/m: the ground a few metres off is still seen through it, the buildings
  // 12 m away are not (two-way transmission exp(-0.6 R)).
  EXPECT_LT(smoke.hard, clear.hard / 2);
  EXPECT_GT(smoke.smoke, smoke.rays / 4);  // the shell of backscatter around the sensor
}

TEST(LidarWorld, AsphaltIsSeenByTheRingsThatReachIt) {
  // smoke_field.yaml at x = 20 m: clear air, asphalt ground (reflectivity 0.2), LiDAR 0.7 m up.
  const auto s = tools::load_simulation(worldtest::scenario_path("smoke_field.yaml"), 17);
  sensors::Rng rng(3);
  sensors::Vlp16Model model(s.scenario.sensors.lidar, rng);
  const auto rig = sim::SensorRig::from(s.scenario.sensors);
  const double t = time_at_x(*s.trajectory, 20.0);
  const double h = (s.trajectory->at(t).T_world_body() * rig.T_body_lidar).translation().z();
  sensors::LidarScanTruth truth;
  const auto scan = model.scan(t, *s.trajectory, rig.T_body_lidar, *s.world, &truth);
  // Ground returns per ring, and the farthest.
  int ground_rings = 0;
  double farthest = 0.0;
  for (int ring = 0; ring < 8; ++ring) {  // the downward rings, -15 .. -1 deg
    int n = 0;
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      if (scan.points[i].ring != ring || truth.points[i].body != 0) continue;
      ++n;
      farthest = std::max<double>(farthest, truth.points[i].range_true);
    }
    if (n > 200) ++ground_rings;
  }
  // A diffuse target of the ground's reflectivity at normal incidence: visible to max range.
  const auto& echo = model.echo_model();
  const double wall_range = std::sqrt(0.2 / std::numbers::pi / echo.threshold());
  std::printf("smoke_field x=20 m, LiDAR %.2f m up: %d ground rings seen, farthest ground return "
              "%.1f m; reflectivity-0.2 target at normal incidence seen to %.0f m\n",
              h, ground_rings, farthest, wall_range);
  // Rings -15..-3 deg meet the ground within h / tan(3 deg) = 13.4 m at h = 0.7 m: all seen.
  EXPECT_GE(ground_rings, 7);
  EXPECT_GT(farthest, 12.0);
  // VLP-16 datasheet: up to 100 m, read for a 10% target: asphalt (0.2) at sqrt(2) x 100 m.
  EXPECT_GT(wall_range, 135.0);
}

}  // namespace
