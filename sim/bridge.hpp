#pragma once
// The bridge: steps the world and feeds each sensor model at its own rate, producing one
// time-ordered stream of measurements with their ground truth beside them. The sensor models
// never see the world; the bridge answers their rays with it (gz-sim's pattern, style.md).
#include <cstdint>
#include <memory>

#include <Eigen/Geometry>

#include "sensors/config.hpp"
#include "sensors/gnss.hpp"
#include "sensors/imu.hpp"
#include "sensors/labels.hpp"
#include "sensors/measurements.hpp"
#include "sim/lidar_degradation.hpp"

namespace afrlio::sim {

class World;
class Trajectory;

enum class SensorKind : std::uint8_t { kImu, kLidar, kRadar, kGnss };

// T_body_sensor of every sensor on the rig (the IMU defines the body frame).
struct SensorRig {
  Eigen::Isometry3d T_body_lidar = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_body_radar = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_body_antenna = Eigen::Isometry3d::Identity();
  static SensorRig from(const sensors::SensorsConfig& config);
};

// One measurement; only the members of `kind` are meaningful. The members are reused from one
// event to the next so that the steady state allocates nothing.
struct SensorEvent {
  SensorKind kind = SensorKind::kImu;
  double t = 0.0;  // when the measurement is complete (a LiDAR scan: its last firing)
  sensors::ImuSample imu;
  sensors::ImuSampleTruth imu_truth;
  sensors::LidarScan lidar;
  sensors::LidarScanTruth lidar_truth;
  LidarDegradation lidar_degradation;
  sensors::RadarScan radar;
  sensors::RadarScanTruth radar_truth;
  sensors::GnssFix gnss;
  sensors::GnssTruth gnss_truth;
};

struct BridgeOptions {
  double radar_phase = 0.05;   // s: the radar frames are offset from the LiDAR scans
  double gnss_phase = 0.0;     // s
  LidarDegradationRule degradation;
};

class Bridge {
 public:
  // Every sensor draws from its own stream of `seed` (sensors/rng.hpp). The stream ends at
  // `duration` seconds. World and trajectory must outlive the bridge.
  Bridge(const World& world, const Trajectory& trajectory, const sensors::SensorsConfig& sensors,
         std::uint64_t seed, double duration, const BridgeOptions& options = {});
  ~Bridge();
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  // Fills the next measurement in time order (ties: IMU, LiDAR, radar, GNSS); false at the end.
  bool next(SensorEvent& event);

  const SensorRig& rig() const;
  double duration() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace afrlio::sim
