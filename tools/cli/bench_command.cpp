// afrlio bench rays SCENARIO.yaml [--json]: the ray engine against the naive Bullet baseline on
// the VLP-16 pattern (16 x 1800 rays, 100 m) cast from poses along the scenario's path.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sensors/mounting.hpp"
#include "sim/naive_bullet_caster.hpp"
#include "sim/ray_bench.hpp"
#include "sim/trajectory.hpp"
#include "sim/world.hpp"
#include "tools/cli/commands.hpp"
#include "tools/scenario/loader.hpp"

namespace afrlio::tools {
namespace {

struct RayBenchArgs {
  std::string scenario;
  bool json = false;
  bool quiet = false;
  int scans = 20;
  int threads = 0;
  int repeats = 3;
};

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

int bench_rays(const RayBenchArgs& args) {
  const Scenario scenario = load_scenario(args.scenario);
  const sim::World world(scenario.world, sim::WorldOptions{args.threads});
  const sim::NaiveBulletCaster baseline(scenario.world);
  const sim::Trajectory trajectory(scenario.trajectory);

  // One VLP-16 turn from each of `scans` poses spread evenly over the drive (mid-interval).
  constexpr int kAzimuths = 1800;
  constexpr double kMaxRange = 100.0;
  const Eigen::Isometry3d T_body_lidar = sensors::T_body_sensor(scenario.sensors.lidar.mounting);
  const double lidar_rate = scenario.sensors.lidar.rate;
  std::vector<std::vector<sensors::Ray>> scans(static_cast<std::size_t>(args.scans));
  for (int k = 0; k < args.scans; ++k) {
    const double t = trajectory.duration() * (k + 0.5) / args.scans;
    const Eigen::Isometry3d T_world_lidar = trajectory.at(t).T_world_body() * T_body_lidar;
    sim::vlp16_scan(T_world_lidar, t, lidar_rate, kMaxRange, kAzimuths, scans[k]);
  }
  const std::size_t per_scan = scans.front().size();
  const std::size_t n_rays = per_scan * scans.size();
  std::vector<sensors::RayHit> hits(n_rays), baseline_hits(n_rays);

  // The engine: every scan once untimed (warm-up), then `repeats` timed passes; the best pass
  // gives the throughput and the median scan time the latency. (On a busy machine, the best of
  // several passes is the figure least disturbed by other processes, for both casters.)
  for (std::size_t k = 0; k < scans.size(); ++k)
    world.cast(scans[k], std::span(hits).subspan(k * per_scan, per_scan));
  double best_pass = 1e300;
  std::vector<double> scan_ms;
  for (int r = 0; r < args.repeats; ++r) {
    double pass = 0.0;
    for (std::size_t k = 0; k < scans.size(); ++k) {
      const auto start = Clock::now();
      world.cast(scans[k], std::span(hits).subspan(k * per_scan, per_scan));
      const double s = seconds_since(start);
      pass += s;
      scan_ms.push_back(1e3 * s);
    }
    best_pass = std::min(best_pass, pass);
  }
  std::nth_element(scan_ms.begin(), scan_ms.begin() + scan_ms.size() / 2, scan_ms.end());
  const double median_scan_ms = scan_ms[scan_ms.size() / 2];

  // The baseline the same way: `repeats` passes, the best counts (it is deterministic, so every
  // pass gives the same hits).
  if (!args.quiet)
    std::cerr << "bench rays: naive baseline, " << args.repeats << " x " << n_rays
              << " rays on one thread...\n";
  double baseline_s = 1e300;
  for (int r = 0; r < args.repeats; ++r) {
    const auto start = Clock::now();
    for (std::size_t k = 0; k < scans.size(); ++k)
      baseline.cast(scans[k], std::span(baseline_hits).subspan(k * per_scan, per_scan));
    baseline_s = std::min(baseline_s, seconds_since(start));
  }

  const sim::HitComparison cmp = sim::compare_hits(hits, baseline_hits, 0.05);
  std::size_t n_hit = 0;
  for (const auto& h : hits) n_hit += h.hit ? 1 : 0;
  const double mrays = static_cast<double>(n_rays) / best_pass / 1e6;
  const double baseline_mrays = static_cast<double>(n_rays) / baseline_s / 1e6;

  if (args.json) {
    nlohmann::json j;
    j["rays"] = n_rays;
    j["mrays_per_s"] = mrays;
    j["baseline_mrays_per_s"] = baseline_mrays;
    j["speedup"] = mrays / baseline_mrays;
    j["threads"] = world.threads();
    j["mismatched_hits"] = cmp.mismatched;
    j["scans"] = scans.size();
    j["scan_ms"] = median_scan_ms;
    j["hit_fraction"] = static_cast<double>(n_hit) / static_cast<double>(n_rays);
    j["static_triangles"] = world.static_mesh().triangles.size();
    j["baseline_objects"] = baseline.object_count();
    std::cout << j.dump() << "\n";
  } else {
    std::printf("scenario          %s\n", scenario.name.c_str());
    std::printf("rays              %zu (%zu scans of %zu, %.1f%% hit)\n", n_rays, scans.size(),
                per_scan, 100.0 * static_cast<double>(n_hit) / static_cast<double>(n_rays));
    std::printf("engine            %.3f Mrays/s on %d threads, %.2f ms per scan (median)\n", mrays,
                world.threads(), median_scan_ms);
    std::printf("naive baseline    %.3f Mrays/s on 1 thread, %zu collision objects\n",
                baseline_mrays, baseline.object_count());
    std::printf("speedup           %.1fx\n", mrays / baseline_mrays);
    std::printf(
        "mismatched hits   %zu (hit/miss differ or ranges > 5 cm apart; max range "
        "difference %.3f m)\n",
        cmp.mismatched, cmp.max_range_difference);
  }
  return kExitOk;
}

}  // namespace

void register_bench(CLI::App& app, CommandResult& result) {
  auto* bench = app.add_subcommand("bench", "Measure the speed of parts of afrlio");
  bench->require_subcommand(1);
  auto args = std::make_shared<RayBenchArgs>();
  auto* rays = bench->add_subcommand("rays",
                                     "Cast the VLP-16 pattern along the scenario's path "
                                     "against the naive Bullet baseline");
  rays->add_option("scenario", args->scenario, "Scenario YAML file")->required();
  rays->add_flag("--json", args->json, "Print one JSON object");
  rays->add_flag("--quiet", args->quiet, "No progress on stderr");
  rays->add_option("--scans", args->scans, "Poses along the path, one VLP-16 turn each")
      ->default_val(20)
      ->check(CLI::Range(1, 1000));
  rays->add_option("--threads", args->threads, "Engine threads (0: all cores)")
      ->default_val(0)
      ->check(CLI::Range(0, 256));
  rays->add_option("--repeats", args->repeats,
                   "Timed passes of the engine and of the baseline (the best of each counts)")
      ->default_val(3)
      ->check(CLI::Range(1, 100));
  rays->callback([args, &result] {
    try {
      result.exit_code = bench_rays(*args);
    } catch (const ScenarioError& e) {
      std::cerr << e.what() << "\n";
      result.exit_code = kExitBadInput;
    } catch (const std::invalid_argument& e) {
      std::cerr << args->scenario << ": " << e.what() << "\n";
      result.exit_code = kExitBadInput;
    }
  });
}

}  // namespace afrlio::tools
