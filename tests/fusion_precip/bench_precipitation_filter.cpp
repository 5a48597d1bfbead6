// Speed of the precipitation filter on a VLP-16-sized scan: 16 rings x 1808 firings (0.2 deg),
// ground at 1.8 m below the sensor and walls 8-40 m away, range noise 3 cm, with a share of the
// firings answered by a flake (intensity 0-1) 1-15 m out, as in snowy_campus at 0.1-1 mm/h.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "fusion/lidar_precipitation_filter.hpp"
#include "tests/fusion_precip/synthetic_beam.hpp"

namespace {

using afrlio::sensors::LidarPoint;

std::vector<LidarPoint> synthetic_scan(double flake_share, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.03);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<LidarPoint> out;
  for (int k = 0; k < 1808; ++k) {
    const double az = 2.0 * std::numbers::pi * k / 1808.0;
    const double wall = 8.0 + 32.0 * (0.5 + 0.5 * std::sin(3.0 * az));  // walls 8-40 m away
    for (int ring = 0; ring < 16; ++ring) {
      const double el = (-15.0 + 2.0 * ring) * std::numbers::pi / 180.0;
      double r = el < 0.0 ? std::min(1.8 / std::sin(-el), wall / std::cos(el)) : wall / std::cos(el);
      float intensity = 20.0f;
      if (u(rng) < flake_share) {
        r = 1.0 + 14.0 * u(rng) * u(rng);
        intensity = static_cast<float>(std::floor(2.0 * u(rng)));
      }
      r += noise(rng);
      out.push_back(afrlio::precip_test::beam_return(r, el, az, ring, k, intensity));
    }
  }
  return out;
}

void BM_PrecipitationFilterClassify(benchmark::State& state) {
  const auto scan = synthetic_scan(double(state.range(0)) / 100.0, 1);
  afrlio::fusion::PrecipitationFilter filter{afrlio::fusion::PrecipitationFilterConfig{}};
  std::vector<std::uint8_t> is_flake;
  std::size_t n = 0;
  for (auto _ : state) {
    n = filter.classify(scan, is_flake);
    benchmark::DoNotOptimize(is_flake.data());
  }
  state.counters["points"] = double(scan.size());
  state.counters["removed"] = double(n);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(scan.size()));
}
BENCHMARK(BM_PrecipitationFilterClassify)->Arg(0)->Arg(6)->Arg(20)->Unit(benchmark::kMicrosecond);

}  // namespace
