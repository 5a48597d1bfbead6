// Rendering a 1000-frame run folder (trajectory.png, scene.png, timeline.png at 1800 x 1350 with
// 2 x 2 supersampling, 41k scene points): the budget is 2 s. Process CPU time counts
// OSMesa's rasteriser threads too.
#include <benchmark/benchmark.h>

#include "tests/render/run_folder.hpp"
#include "tools/render/render_run.hpp"

namespace {

void BM_RenderRun1000Frames(benchmark::State& state) {
  afrlio::tests::TempDir folder("bench");
  afrlio::tests::write_run_folder(folder.path());
  for (auto _ : state) benchmark::DoNotOptimize(afrlio::tools::render_run(folder.path()));
}
BENCHMARK(BM_RenderRun1000Frames)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

void BM_LoadRun1000Frames(benchmark::State& state) {
  afrlio::tests::TempDir folder("bench-load");
  afrlio::tests::write_run_folder(folder.path());
  for (auto _ : state) benchmark::DoNotOptimize(afrlio::tools::load_run(folder.path()));
}
BENCHMARK(BM_LoadRun1000Frames)->Unit(benchmark::kMillisecond);

void BM_TrajectoryOnly(benchmark::State& state) {
  afrlio::tests::TempDir folder("bench-traj");
  afrlio::tests::write_run_folder(folder.path());
  afrlio::tools::RenderOptions o;
  o.draw_scene = o.draw_timeline = false;
  o.supersample = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(afrlio::tools::render_run(folder.path(), o));
}
BENCHMARK(BM_TrajectoryOnly)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace
