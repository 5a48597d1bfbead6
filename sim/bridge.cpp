#include "sim/bridge.hpp"

#include <array>
#include <limits>
#include <optional>
#include <vector>

#include "sensors/mounting.hpp"
#include "sensors/radar_model.hpp"
#include "sensors/rng.hpp"
#include "sensors/vlp16_model.hpp"
#include "sim/trajectory.hpp"
#include "sim/world.hpp"

namespace afrlio::sim {

SensorRig SensorRig::from(const sensors::SensorsConfig& config) {
  SensorRig rig;
  rig.T_body_lidar = sensors::T_body_sensor(config.lidar.mounting);
  rig.T_body_radar = sensors::T_body_sensor(config.radar.mounting);
  rig.T_body_antenna = sensors::T_body_sensor(config.gps.mounting);
  return rig;
}

struct Bridge::Impl {
  Impl(const World& w, const Trajectory& traj, const sensors::SensorsConfig& s, std::uint64_t seed,
       double dur, const BridgeOptions& opt)
      : world(w),
        trajectory(traj),
        config(s),
        options(opt),
        duration(dur),
        rig(SensorRig::from(s)),
        lidar_rng(sensors::make_rng(seed, sensors::RngStream::kLidar)),
        radar_rng(sensors::make_rng(seed, sensors::RngStream::kRadar)) {
    if (s.imu.enabled)
      imu.emplace(s.imu, sensors::make_rng(seed, sensors::RngStream::kImu), 0.0);
    if (s.gps.enabled)
      gnss.emplace(s.gps, sensors::make_rng(seed, sensors::RngStream::kGnss), opt.gnss_phase);
    if (s.lidar.enabled) lidar.emplace(s.lidar, lidar_rng);
    if (s.radar.enabled) radar.emplace(s.radar, radar_rng);
  }

  // The time at which the next measurement of each sensor is complete (infinity: none).
  double next_time(SensorKind kind) const {
    constexpr double kNever = std::numeric_limits<double>::infinity();
    switch (kind) {
      case SensorKind::kImu: return imu ? imu->next_time() : kNever;
      case SensorKind::kLidar:
        return lidar ? lidar_start() + lidar_span() : kNever;
      case SensorKind::kRadar:
        return radar ? options.radar_phase + double(radar_index) / config.radar.rate : kNever;
      case SensorKind::kGnss: return gnss ? gnss->next_time() : kNever;
    }
    return kNever;
  }
  double lidar_start() const { return double(lidar_index) / config.lidar.rate; }
  double lidar_span() const {
    return lidar->time_offset(lidar->rays_per_scan() - 1);
  }

  void produce(SensorKind kind, SensorEvent& e) {
    e.kind = kind;
    switch (kind) {
      case SensorKind::kImu:
        e.imu = imu->next(trajectory, &e.imu_truth);
        e.t = e.imu.t;
        break;
      case SensorKind::kLidar: {
        const double t0 = lidar_start();
        const auto rays = lidar->make_rays(t0, trajectory, rig.T_body_lidar);
        hits.resize(rays.size());
        world.cast(rays, hits);
        e.lidar = lidar->convert(hits, &e.lidar_truth);
        e.lidar_degradation = assess_lidar_degradation(
            rays, hits, e.lidar_truth, lidar->echo_model(), config.lidar.min_range,
            config.lidar.max_range, options.degradation);
        e.t = e.lidar.t_end;
        ++lidar_index;
        break;
      }
      case SensorKind::kRadar: {
        const double t = next_time(SensorKind::kRadar);
        e.radar = radar->scan(t, trajectory, rig.T_body_radar, world, &e.radar_truth);
        e.t = t;
        ++radar_index;
        break;
      }
      case SensorKind::kGnss: {
        const double t = gnss->next_time();
        e.gnss = gnss->measure(trajectory.at(t), rig.T_body_antenna, world, &e.gnss_truth);
        e.t = t;
        break;
      }
    }
  }

  const World& world;
  const Trajectory& trajectory;
  sensors::SensorsConfig config;
  BridgeOptions options;
  double duration;
  SensorRig rig;
  sensors::Rng lidar_rng, radar_rng;
  std::optional<sensors::ImuModel> imu;
  std::optional<sensors::GnssModel> gnss;
  std::optional<sensors::Vlp16Model> lidar;
  std::optional<sensors::RadarModel> radar;
  std::uint64_t lidar_index = 0, radar_index = 0;
  std::vector<sensors::RayHit> hits;
};

Bridge::Bridge(const World& world, const Trajectory& trajectory,
               const sensors::SensorsConfig& sensors, std::uint64_t seed, double duration,
               const BridgeOptions& options)
    : impl_(std::make_unique<Impl>(world, trajectory, sensors, seed, duration, options)) {}

Bridge::~Bridge() = default;

bool Bridge::next(SensorEvent& event) {
  constexpr std::array kOrder{SensorKind::kImu, SensorKind::kLidar, SensorKind::kRadar,
                              SensorKind::kGnss};
  SensorKind best = SensorKind::kImu;
  double best_t = std::numeric_limits<double>::infinity();
  for (SensorKind k : kOrder) {
    const double t = impl_->next_time(k);
    if (t < best_t) best_t = t, best = k;  // strict: ties keep the earlier kind
  }
  if (!(best_t <= impl_->duration)) return false;
  impl_->produce(best, event);
  return true;
}

const SensorRig& Bridge::rig() const { return impl_->rig; }
double Bridge::duration() const { return impl_->duration; }

}  // namespace afrlio::sim
