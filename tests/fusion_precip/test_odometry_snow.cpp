// The odometry in snow (issue 8, R_A2): the first seconds of scenarios/snowy_campus.yaml, GPS off,
// in clear weather and at 0.5 mm/h (a fifth of the returns are flakes), AF-RLIO with the
// precipitation filter on and off fed from one simulation. With the filter the snowy run stays
// close to the clear one; without it the flakes pull the scan-to-map match away.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "odometry_harness.hpp"
#include "sim/bridge.hpp"
#include "sim/trajectory.hpp"
#include "sim/world.hpp"
#include "tools/scenario/loader.hpp"

namespace afrlio::precip_test {
namespace {

using odometry_test::Frame;

constexpr double kDuration = 20.0;  // s of the loop: 40 m along its first straight

struct SnowRun {
  std::vector<Frame> frames;
  std::size_t precipitation_removed = 0;
  std::uint64_t switches = 0;
  bool finite = true;
};

// One simulation of the scene, every configuration fed the same measurements.
std::vector<SnowRun> run(double rate_mm_h, const std::vector<fusion::OdometryConfig>& configs) {
  const tools::Scenario sc = tools::load_scenario(std::string(AFRLIO_SOURCE_DIR) + "/scenarios/snowy_campus.yaml");
  sim::WorldConfig world_config = sc.world;
  if (rate_mm_h > 0.0) world_config.precipitation.rate_mm_h = rate_mm_h;
  else world_config.precipitation = sim::PrecipitationConfig{};
  sensors::SensorsConfig sensors = sc.sensors;
  sensors.gps.enabled = false;
  sim::WorldOptions wopt;
  wopt.threads = 2;
  const sim::World world(world_config, wopt);
  const sim::Trajectory trajectory(sc.trajectory);
  sim::Bridge bridge(world, trajectory, sensors, sc.seed, kDuration);
  const fusion::Extrinsics extrinsics{bridge.rig().T_body_lidar, bridge.rig().T_body_radar};
  std::vector<std::unique_ptr<fusion::Odometry>> odometry;
  for (const auto& c : configs) odometry.push_back(std::make_unique<fusion::Odometry>(c, extrinsics));
  std::vector<SnowRun> runs(configs.size());
  sim::SensorEvent ev;
  fusion::LidarFrameReport report;
  while (bridge.next(ev)) {
    for (std::size_t k = 0; k < odometry.size(); ++k) {
      fusion::Odometry& o = *odometry[k];
      if (ev.kind == sim::SensorKind::kImu) o.add_imu(ev.imu);
      if (ev.kind == sim::SensorKind::kRadar) o.add_radar(ev.radar);
      if (ev.kind != sim::SensorKind::kLidar) continue;
      const auto e = o.add_lidar(ev.lidar, &report);
      if (!e || !e->valid) continue;
      Frame f;
      f.t = e->t;
      f.T_est = e->T_world_body;
      f.T_true = trajectory.at(e->t).T_world_body();
      f.mode = e->mode;
      runs[k].frames.push_back(f);
      runs[k].precipitation_removed += report.points_precipitation;
      runs[k].finite = runs[k].finite && f.T_est.matrix().allFinite();
    }
  }
  for (std::size_t k = 0; k < odometry.size(); ++k) runs[k].switches = odometry[k]->counters().switches;
  return runs;
}

fusion::OdometryConfig afrlio(bool filter) {
  fusion::OdometryConfig c;
  c.method = fusion::Method::kAfrlio;
  c.precipitation.enabled = filter;
  return c;
}

struct Results {
  SnowRun clear, snow_on, snow_off;
};

const Results& results() {
  static const Results r = [] {
    Results out;
    out.clear = run(0.0, {afrlio(true)}).front();
    auto snow = run(0.5, {afrlio(true), afrlio(false)});
    out.snow_on = snow[0];
    out.snow_off = snow[1];
    std::printf("APE clear %.3f m | 0.5 mm/h filter on %.3f m (%.0f flakes removed per scan), off %.3f m\n",
                odometry_test::ape_rmse(out.clear.frames), odometry_test::ape_rmse(out.snow_on.frames),
                double(out.snow_on.precipitation_removed) / double(std::max<std::size_t>(out.snow_on.frames.size(), 1)),
                odometry_test::ape_rmse(out.snow_off.frames));
    return out;
  }();
  return r;
}

TEST(OdometrySnow, EveryRunTracksTheWholeStretch) {
  for (const SnowRun* r : {&results().clear, &results().snow_on, &results().snow_off}) {
    EXPECT_TRUE(r->finite);
    EXPECT_GT(r->frames.size(), static_cast<std::size_t>(kDuration * 10.0 * 0.8));
  }
}

TEST(OdometrySnow, WithTheFilterTheSnowyRunStaysCloseToTheClearOne) {
  const double clear = odometry_test::ape_rmse(results().clear.frames);
  const double snow = odometry_test::ape_rmse(results().snow_on.frames);
  // Measured (20 s, GPS off): clear 0.002 m, 0.5 mm/h with the filter 0.003 m, without 0.092 m.
  EXPECT_LE(snow, clear + 0.02);
}

TEST(OdometrySnow, WithoutTheFilterTheFlakesDegradeTheEstimate) {
  EXPECT_GE(odometry_test::ape_rmse(results().snow_off.frames), 3.0 * odometry_test::ape_rmse(results().snow_on.frames));
}

TEST(OdometrySnow, TheFilterRemovesTheFlakesAndNoSwitchToRadar) {
  EXPECT_GT(results().snow_on.precipitation_removed, 0u);
  EXPECT_EQ(results().snow_off.precipitation_removed, 0u);
  EXPECT_EQ(results().clear.switches, 0u);
  EXPECT_EQ(results().snow_on.switches, 0u);
}

}  // namespace
}  // namespace afrlio::precip_test
