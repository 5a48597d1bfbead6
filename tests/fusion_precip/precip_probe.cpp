// Development probe (not a test): the precipitation filter on a snowy scenario.
//   precip_probe scan FILE.yaml [rate_mm_h] [duration] [key=value ...]
//     per-scan precision / recall of the filter against the simulator's labels, the share of
//     surface points removed, the flakes' range and intensity, the time per scan;
//   precip_probe odom FILE.yaml [rate_mm_h] [duration] [key=value ...]
//     odometry APE (GPS off) of afrlio and lio with the filter off and on.
// Keys: max_intensity, max_range, multiplier, min_radius, min_neighbours.
// The labels are read (snow_score.cpp) to score the filter; the filter never sees them.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "fusion/lidar_precipitation_filter.hpp"
#include "odometry_harness.hpp"
#include "snow_score.hpp"
#include "tools/scenario/loader.hpp"

using namespace afrlio;

namespace {

void set_key(fusion::PrecipitationFilterConfig& c, const std::string& a) {
  const auto eq = a.find('=');
  const std::string k = a.substr(0, eq);
  const double v = std::stod(a.substr(eq + 1));
  if (k == "max_intensity") c.max_intensity = static_cast<float>(v);
  else if (k == "max_range") c.max_range = v;
  else if (k == "multiplier") c.radius_multiplier = v;
  else if (k == "min_radius") c.min_radius = v;
  else if (k == "min_neighbours") c.min_neighbours = static_cast<int>(v);
}

int scan_mode(const odometry_test::Scene& scene, const fusion::PrecipitationFilterConfig& config) {
  const precip_test::SnowScore s =
      precip_test::score_filter({scene.world, scene.trajectory, scene.sensors, scene.seed, scene.duration}, config);
  std::printf("scans %zu  points/scan %.0f  flakes %.2f%%  range median %.1f p95 %.1f p99 %.1f max %.1f\n", s.scans,
              double(s.points) / double(std::max<std::size_t>(s.scans, 1)), 100.0 * s.flake_share(),
              precip_test::quantile(s.flake_range, 0.5), precip_test::quantile(s.flake_range, 0.95),
              precip_test::quantile(s.flake_range, 0.99), precip_test::quantile(s.flake_range, 1.0));
  std::printf("flake intensity 0..7+:");
  for (int k : s.flake_intensity) std::printf(" %d", k);
  std::printf("\nmissed flakes by intensity:");
  for (int k : s.missed_intensity) std::printf(" %d", k);
  std::printf("\nrecall %.4f  precision %.4f  surface removed %.4f%% (%zu of %zu, %.1f per scan)\n", s.recall(),
              s.precision(), 100.0 * s.surface_removed_share(), s.surface_removed, s.surface,
              double(s.surface_removed) / double(std::max<std::size_t>(s.scans, 1)));
  std::printf("false removals range median %.1f p95 %.1f; smoke removed %zu / %zu\n",
              precip_test::quantile(s.false_removal_range, 0.5), precip_test::quantile(s.false_removal_range, 0.95),
              s.smoke_removed, s.smoke);
  std::printf("false removals by ring:");
  for (int k : s.false_removal_ring) std::printf(" %d", k);
  std::printf("\nfalse removals by intensity:");
  for (int k : s.false_removal_intensity) std::printf(" %d", k);
  std::printf("\n");
  std::vector<double> ms = s.ms;
  std::sort(ms.begin(), ms.end());
  if (!ms.empty())
    std::printf("classify ms/scan median %.3f p99 %.3f max %.3f\n", ms[ms.size() / 2], ms[ms.size() * 99 / 100],
                ms.back());
  return 0;
}

int odom_mode(const odometry_test::Scene& scene, const fusion::PrecipitationFilterConfig& config) {
  for (bool on : {false, true}) {
    odometry_test::RunOptions options;
    options.methods = {fusion::Method::kAfrlio, fusion::Method::kLio};
    options.config.precipitation = config;
    options.config.precipitation.enabled = on;
    const auto results = odometry_test::run_scene(scene, options);
    for (const auto& r : results) {
      std::size_t radar_frames = 0, removed = 0;
      for (const auto& f : r.frames) {
        radar_frames += f.mode == fusion::Mode::kRadar;
        removed += f.report.points_precipitation;
      }
      std::printf("filter %-3s %-6s APE %.3f m  end drift %.3f m of %.0f m  radar-mode frames %zu / %zu  "
                  "removed/scan %.0f\n",
                  on ? "on" : "off", odometry_test::method_name(r.method), odometry_test::ape_rmse(r.frames),
                  odometry_test::end_drift(r.frames), odometry_test::path_length(r.frames), radar_frames,
                  r.frames.size(), r.frames.empty() ? 0.0 : double(removed) / double(r.frames.size()));
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s scan|odom FILE.yaml [rate_mm_h] [duration] [key=value ...]\n", argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  const tools::Scenario sc = tools::load_scenario(argv[2]);
  odometry_test::Scene scene{sc.name, sc.world, sc.trajectory, sc.sensors, sc.seed, sc.duration};
  fusion::PrecipitationFilterConfig config;
  int positional = 0;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.find('=') != std::string::npos) {
      set_key(config, a);
    } else if (positional++ == 0) {
      const double rate = std::stod(a);
      if (rate > 0.0) scene.world.precipitation.rate_mm_h = rate;
      else scene.world.precipitation = sim::PrecipitationConfig{};
    } else {
      scene.duration = std::stod(a);
    }
  }
  return mode == "scan" ? scan_mode(scene, config) : odom_mode(scene, config);
}
