#include "snow_score.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "sensors/labels.hpp"
#include "sim/bridge.hpp"
#include "sim/trajectory.hpp"
#include "sim/world.hpp"

namespace afrlio::precip_test {

SnowScore score_filter(const SnowScene& scene, const fusion::PrecipitationFilterConfig& config) {
  sim::WorldOptions wopt;
  wopt.threads = 2;
  const sim::World world(scene.world, wopt);
  const sim::Trajectory trajectory(scene.trajectory);
  sim::Bridge bridge(world, trajectory, scene.sensors, scene.seed, scene.duration);
  fusion::PrecipitationFilter filter(config);
  std::vector<std::uint8_t> is_flake;
  SnowScore s;
  sim::SensorEvent ev;
  while (bridge.next(ev)) {
    if (ev.kind != sim::SensorKind::kLidar) continue;
    const auto t0 = std::chrono::steady_clock::now();
    filter.classify(ev.lidar.points, is_flake);
    s.ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    ++s.scans;
    s.points += ev.lidar.points.size();
    for (std::size_t i = 0; i < ev.lidar.points.size(); ++i) {
      const sensors::LidarPoint& p = ev.lidar.points[i];
      const sensors::LidarLabel label = ev.lidar_truth.points[i].label;
      const bool removed = is_flake[i] != 0;
      const float r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
      const auto bin = static_cast<std::size_t>(std::clamp(static_cast<int>(p.intensity), 0, 7));
      if (label == sensors::LidarLabel::kPrecipitation) {
        ++s.flakes;
        s.flake_range.push_back(r);
        ++s.flake_intensity[bin];
        if (removed) ++s.flakes_removed;
        else ++s.missed_intensity[bin];
        continue;
      }
      ++s.surface;
      if (label == sensors::LidarLabel::kSmoke) {
        ++s.smoke;
        s.smoke_removed += removed ? 1 : 0;
      }
      if (removed) {
        ++s.surface_removed;
        s.false_removal_range.push_back(r);
        ++s.false_removal_ring[std::min<std::size_t>(p.ring, 15)];
        ++s.false_removal_intensity[bin];
      }
    }
  }
  return s;
}

float quantile(std::vector<float> v, double q) {
  if (v.empty()) return 0.0f;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * double(v.size() - 1))];
}

}  // namespace afrlio::precip_test
