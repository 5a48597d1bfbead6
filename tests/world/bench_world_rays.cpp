// Google Benchmark of the ray engine: one VLP-16 turn (16 x 1800 rays, 100 m) in a tunnel and in
// a city of 320 boxes, on 1 and on all threads, against the naive Bullet baseline.
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "sim/naive_bullet_caster.hpp"
#include "sim/ray_bench.hpp"
#include "sim/world.hpp"

namespace afrlio::sim {
namespace {

WorldConfig tunnel_world() {
  WorldConfig w;
  w.ground.size = {700.0, 200.0};
  TunnelConfig t;
  t.from = {100.0, 0.0};
  t.to = {300.0, 0.0};
  w.tunnels.push_back(t);
  BoxConfig b;
  b.center = {50.0, 20.0, 4.0};
  b.size = {16.0, 8.0, 8.0};
  w.boxes.push_back(b);
  return w;
}

WorldConfig boxes_world() {
  WorldConfig w;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 16; ++j) {
      BoxConfig b;
      const double h = 3.0 + (i * 7 + j * 3) % 9;
      b.center = {-150.0 + 15.0 * i, -120.0 + 15.0 * j + (j >= 8 ? 10.0 : 0.0), 0.5 * h};
      b.size = {6.0 + (i + j) % 4, 5.0 + (i * j) % 3, h};
      b.yaw_deg = 5.0 * ((i + 2 * j) % 7);
      w.boxes.push_back(b);
    }
  return w;
}

Eigen::Isometry3d pose(double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, 1.0, 0.7);
  return T;
}

void run_engine(benchmark::State& state, const WorldConfig& w, double x) {
  const World world(w, WorldOptions{static_cast<int>(state.range(0))});
  std::vector<sensors::Ray> rays;
  vlp16_scan(pose(x), 0.0, 10.0, 100.0, 1800, rays);
  std::vector<sensors::RayHit> hits(rays.size());
  for (auto _ : state) {
    world.cast(rays, hits);
    benchmark::DoNotOptimize(hits.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * rays.size()));
  state.counters["threads"] = world.threads();
}

void run_naive(benchmark::State& state, const WorldConfig& w, double x) {
  const NaiveBulletCaster naive(w);
  std::vector<sensors::Ray> rays;
  vlp16_scan(pose(x), 0.0, 10.0, 100.0, 1800, rays);
  std::vector<sensors::RayHit> hits(rays.size());
  for (auto _ : state) {
    naive.cast(rays, hits);
    benchmark::DoNotOptimize(hits.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * rays.size()));
}

void BM_TunnelScan(benchmark::State& s) { run_engine(s, tunnel_world(), 180.0); }
void BM_TunnelScanNaive(benchmark::State& s) { run_naive(s, tunnel_world(), 180.0); }
void BM_BoxesScan(benchmark::State& s) { run_engine(s, boxes_world(), 0.0); }
void BM_BoxesScanNaive(benchmark::State& s) { run_naive(s, boxes_world(), 0.0); }

BENCHMARK(BM_TunnelScan)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TunnelScanNaive)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BoxesScan)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BoxesScanNaive)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace afrlio::sim
