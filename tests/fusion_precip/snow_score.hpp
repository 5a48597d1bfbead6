#pragma once
// Scores the precipitation filter (fusion/lidar_precipitation_filter.hpp) on simulated scans
// against the simulator's per-point labels, for the tests and the probe of this folder. The
// labels are read here only; the filter sees what a VLP-16 reports.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fusion/lidar_precipitation_filter.hpp"
#include "sensors/config.hpp"
#include "sim/config.hpp"

namespace afrlio::precip_test {

struct SnowScene {
  sim::WorldConfig world;
  sim::TrajectoryConfig trajectory;
  sensors::SensorsConfig sensors;
  std::uint64_t seed = 1;
  double duration = 5.0;  // s of simulated time (10 scans per second)
};

struct SnowScore {
  std::size_t scans = 0, points = 0;
  std::size_t flakes = 0, flakes_removed = 0;    // returns labelled precipitation
  std::size_t surface = 0, surface_removed = 0;  // every other return (static, dynamic, smoke)
  std::size_t smoke = 0, smoke_removed = 0;
  std::vector<float> flake_range, false_removal_range;  // m
  std::vector<int> flake_intensity = std::vector<int>(8, 0);  // histogram 0..7+
  std::vector<int> missed_intensity = std::vector<int>(8, 0);
  std::vector<int> false_removal_ring = std::vector<int>(16, 0);
  std::vector<int> false_removal_intensity = std::vector<int>(8, 0);
  std::vector<double> ms;  // classify time per scan

  double recall() const { return flakes ? double(flakes_removed) / double(flakes) : 1.0; }
  double precision() const {
    const std::size_t removed = flakes_removed + surface_removed;
    return removed ? double(flakes_removed) / double(removed) : 1.0;
  }
  double surface_removed_share() const { return surface ? double(surface_removed) / double(surface) : 0.0; }
  double flake_share() const { return points ? double(flakes) / double(points) : 0.0; }
};

// Simulates the scene's LiDAR and classifies every scan with `config`.
SnowScore score_filter(const SnowScene& scene, const fusion::PrecipitationFilterConfig& config);

// The q-quantile (0..1) of v (0 when empty).
float quantile(std::vector<float> v, double q);

}  // namespace afrlio::precip_test
