// Speed of all four sensor models together in the real world (issue 4: at least 10x real time):
// the bridge streams IMU, LiDAR, radar and GNSS of a scenario for `seconds` simulated seconds; the
// counter realtime_x is simulated seconds per wall second (UseRealTime: the world casts on all
// cores). Loading the scenario and the lead-in to t0 are not timed.
#include <string>

#include <benchmark/benchmark.h>

#include "sim/bridge.hpp"
#include "tools/scenario/simulation.hpp"

namespace {

using namespace afrlio;

void run_scenario(benchmark::State& state, const std::string& name, double t0, double seconds) {
  const auto s = tools::load_simulation(std::string(AFRLIO_SOURCE_DIR) + "/scenarios/" + name);
  long points = 0;
  double simulated = 0.0;
  for (auto _ : state) {
    // The bridge always starts at t = 0; the untimed lead-in brings it to t0.
    state.PauseTiming();
    sim::Bridge bridge(*s.world, *s.trajectory, s.scenario.sensors, s.seed, t0 + seconds);
    sim::SensorEvent e;
    while (bridge.next(e) && e.t < t0) {
    }
    state.ResumeTiming();
    while (bridge.next(e)) {
      if (e.kind == sim::SensorKind::kLidar) points += static_cast<long>(e.lidar.points.size());
      if (e.kind == sim::SensorKind::kRadar) points += static_cast<long>(e.radar.points.size());
    }
    simulated += seconds;
  }
  state.counters["realtime_x"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["points_per_s"] = benchmark::Counter(static_cast<double>(points),
                                                      benchmark::Counter::kIsRate);
}

// demo: buildings, smoke and a tunnel (from 20 s: smoke, then the tunnel at about 30-45 s).
void BM_Sensors_Demo(benchmark::State& s) { run_scenario(s, "demo.yaml", 20.0, 20.0); }
// crowd: seven pedestrians in a plaza.
void BM_Sensors_Crowd(benchmark::State& s) { run_scenario(s, "crowd.yaml", 5.0, 20.0); }
// tunnel_gnss: inside the 400 m tunnel (multipath mirror rays for every wall beam).
void BM_Sensors_Tunnel(benchmark::State& s) { run_scenario(s, "tunnel_gnss.yaml", 20.0, 10.0); }

BENCHMARK(BM_Sensors_Demo)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_Sensors_Crowd)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_Sensors_Tunnel)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
