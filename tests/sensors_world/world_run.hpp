#pragma once
// Runs the real simulator (scenario file -> World + Trajectory -> Bridge) and records every
// measurement with its truth and the body's true state, for integration tests that measure the
// sensor models and the pre-processing against the simulator's labels. Labels stay in tests.
#include <cstdint>
#include <string>
#include <vector>

#include "sensors/config.hpp"
#include "sensors/labels.hpp"
#include "sensors/measurements.hpp"
#include "sensors/truth.hpp"
#include "sim/bridge.hpp"
#include "tools/scenario/simulation.hpp"

namespace afrlio::worldtest {

struct RadarRecord {
  sensors::RadarScan scan;
  sensors::RadarScanTruth truth;
  sensors::BodyState body;  // true body state at scan.t
};

struct LidarRecord {
  sensors::LidarScan scan;
  sensors::LidarScanTruth truth;
  sensors::BodyState body_end;  // true body state at scan.t_end
};

struct GnssRecord {
  sensors::GnssFix fix;
  sensors::GnssTruth truth;
  sensors::BodyState body;
};

struct SensorMask {
  bool imu = true, lidar = true, radar = true, gnss = true;
};

struct Recording {
  tools::Simulation sim;  // owns the world and the trajectory
  sim::SensorRig rig;
  std::vector<sensors::ImuSample> imu;
  std::vector<RadarRecord> radar;
  std::vector<LidarRecord> lidar;
  std::vector<GnssRecord> gnss;
};

inline std::string scenario_path(const std::string& name) {
  return std::string(AFRLIO_SOURCE_DIR) + "/scenarios/" + name;
}

// Simulates `scenario` (a file name in scenarios/) with `seed` for `duration` s and keeps the
// events stamped at or after keep_from (IMU samples are always kept).
inline Recording record(const std::string& scenario, std::uint64_t seed, double duration,
                        SensorMask mask = {}, double keep_from = 0.0) {
  Recording r;
  r.sim = tools::load_simulation(scenario_path(scenario), static_cast<long long>(seed));
  sensors::SensorsConfig sensors = r.sim.scenario.sensors;
  sensors.imu.enabled = sensors.imu.enabled && mask.imu;
  sensors.lidar.enabled = sensors.lidar.enabled && mask.lidar;
  sensors.radar.enabled = sensors.radar.enabled && mask.radar;
  sensors.gps.enabled = sensors.gps.enabled && mask.gnss;
  r.sim.scenario.sensors = sensors;
  sim::Bridge bridge(*r.sim.world, *r.sim.trajectory, sensors, r.sim.seed, duration);
  r.rig = bridge.rig();
  sim::SensorEvent e;
  while (bridge.next(e)) {
    if (e.kind == sim::SensorKind::kImu) {
      r.imu.push_back(e.imu);
      continue;
    }
    if (e.t < keep_from) continue;
    switch (e.kind) {
      case sim::SensorKind::kRadar:
        r.radar.push_back({e.radar, e.radar_truth, r.sim.trajectory->at(e.radar.t)});
        break;
      case sim::SensorKind::kLidar:
        r.lidar.push_back({e.lidar, e.lidar_truth, r.sim.trajectory->at(e.lidar.t_end)});
        break;
      case sim::SensorKind::kGnss:
        r.gnss.push_back({e.gnss, e.gnss_truth, r.sim.trajectory->at(e.gnss.t)});
        break;
      default:
        break;
    }
  }
  return r;
}

}  // namespace afrlio::worldtest
