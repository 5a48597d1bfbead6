// Speed of the front end per VLP-16 frame (issue 6 speed gate: median <= 10 ms, p99 <= 30 ms on
// one core). The clear scene is simulated once into memory; each benchmark iteration feeds one
// frame's worth of events (the IMU samples, the radar frame and the LiDAR scan of 0.1 s) and is
// timed alone. median_ms and p99_ms (wall) and median_cpu_ms and p99_cpu_ms (this thread's CPU
// time, which other processes on a loaded machine do not inflate) are reported as counters.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "odometry_harness.hpp"
#include "sim/trajectory.hpp"
#include "sim/world.hpp"

namespace afrlio::odometry_test {
namespace {

struct Recording {
  std::vector<sim::SensorEvent> events;
  fusion::Extrinsics extrinsics;
};

const Recording& recording() {
  static const Recording rec = [] {
    Recording r;
    Scene scene = clear_scene();
    scene.duration = 30.0;
    const sim::World world(scene.world);
    const sim::Trajectory truth(scene.trajectory);
    sim::Bridge bridge(world, truth, scene.sensors, scene.seed, scene.duration);
    r.extrinsics = {bridge.rig().T_body_lidar, bridge.rig().T_body_radar};
    sim::SensorEvent e;
    while (bridge.next(e)) {
      if (e.kind == sim::SensorKind::kGnss) continue;
      sim::SensorEvent copy;
      copy.kind = e.kind;
      copy.t = e.t;
      copy.imu = e.imu;
      if (e.kind == sim::SensorKind::kLidar) copy.lidar = e.lidar;
      if (e.kind == sim::SensorKind::kRadar) copy.radar = e.radar;
      r.events.push_back(std::move(copy));
    }
    return r;
  }();
  return rec;
}

void feed(fusion::Odometry& o, const sim::SensorEvent& e) {
  switch (e.kind) {
    case sim::SensorKind::kImu: o.add_imu(e.imu); break;
    case sim::SensorKind::kLidar: benchmark::DoNotOptimize(o.add_lidar(e.lidar)); break;
    case sim::SensorKind::kRadar: benchmark::DoNotOptimize(o.add_radar(e.radar)); break;
    case sim::SensorKind::kGnss: break;
  }
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

double percentile(std::vector<double>& v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * double(v.size())))];
}

void BM_OdometryFrame(benchmark::State& state) {
  const Recording& rec = recording();
  fusion::OdometryConfig config;
  config.method = static_cast<fusion::Method>(state.range(0));
  std::unique_ptr<fusion::Odometry> odo;
  std::size_t next = 0;
  auto restart = [&] {
    odo = std::make_unique<fusion::Odometry>(config, rec.extrinsics);
    next = 0;
    // Untimed warm-up: the static start (initialisation, first map) and the first metres.
    while (next < rec.events.size() && rec.events[next].t < 4.0) feed(*odo, rec.events[next++]);
  };
  restart();
  std::vector<double> ms, cpu_ms;
  for (auto _ : state) {
    if (next >= rec.events.size()) {
      state.PauseTiming();
      restart();
      state.ResumeTiming();
    }
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_seconds();
    while (next < rec.events.size()) {
      const bool lidar = rec.events[next].kind == sim::SensorKind::kLidar;
      feed(*odo, rec.events[next++]);
      if (lidar) break;
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu_ms.push_back(1e3 * (thread_cpu_seconds() - c0));
    state.SetIterationTime(dt);
    ms.push_back(1e3 * dt);
  }
  if (!ms.empty()) {
    state.counters["median_ms"] = percentile(ms, 0.5);
    state.counters["p99_ms"] = percentile(ms, 0.99);
    state.counters["max_ms"] = ms.back();
    state.counters["median_cpu_ms"] = percentile(cpu_ms, 0.5);
    state.counters["p99_cpu_ms"] = percentile(cpu_ms, 0.99);
  }
  state.counters["map_MB"] = odo->map_memory_bytes() / 1e6;
}

BENCHMARK(BM_OdometryFrame)
    ->ArgName("method")
    ->Arg(static_cast<int>(fusion::Method::kLio))
    ->Arg(static_cast<int>(fusion::Method::kRio))
    ->Arg(static_cast<int>(fusion::Method::kLrio))
    ->Arg(static_cast<int>(fusion::Method::kAfrlio))
    ->UseManualTime()
    ->Iterations(520)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace afrlio::odometry_test
