// Speed of the pre-processing on real simulator frames (issue 5 budgets: radar pre-processing
// <= 1 ms per frame, deskew + dynamic removal <= 3 ms per scan): frames of crowd.yaml and
// traffic.yaml recorded once from the bridge, then processed in a loop.
#include <algorithm>
#include <optional>
#include <vector>

#include <benchmark/benchmark.h>

#include "fusion/radar_tracks.hpp"
#include "tests/preprocess_world/preprocess_eval.hpp"

namespace {

using namespace afrlio;

const worldtest::Recording& recording(int which) {
  static const worldtest::Recording crowd = worldtest::record("crowd.yaml", 12, 12.0, {}, 4.0);
  static const worldtest::Recording traffic = worldtest::record("traffic.yaml", 13, 12.0, {}, 4.0);
  return which == 0 ? crowd : traffic;
}

void BM_RadarPreprocessWorld(benchmark::State& state) {
  const auto& rec = recording(static_cast<int>(state.range(0)));
  const fusion::RadarPreprocessor pre(fusion::RadarPreprocessConfig{}, rec.rig.T_body_radar);
  std::size_t k = 0;
  long points = 0;
  for (auto _ : state) {
    const auto& f = rec.radar[k++ % rec.radar.size()];
    points += static_cast<long>(f.scan.points.size());
    auto out = pre.process(f.scan, worldtest::imu_at(rec.imu, f.scan.t).gyro);
    benchmark::DoNotOptimize(out);
  }
  state.counters["points_per_frame"] = double(points) / double(state.iterations());
}
BENCHMARK(BM_RadarPreprocessWorld)->Arg(0)->Arg(1)->ArgName("traffic")->Unit(benchmark::kMillisecond);

Eigen::Isometry3d pose(const sensors::BodyState& b) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = b.q_world_body.toRotationMatrix();
  T.translation() = b.p_world_body;
  return T;
}

// The IMU samples from t0 to t_end + 0.02 s and the trajectory they integrate to from the true
// state at t0 (the deskew's input); no trajectory when there are no samples.
struct ImuWindow {
  std::vector<sensors::ImuSample> samples;
  std::optional<fusion::PoseTrajectory> traj;
};
ImuWindow imu_window(const worldtest::Recording& rec, double t0, double t_end) {
  ImuWindow w;
  for (const auto& s : rec.imu)
    if (s.t >= t0 && s.t <= t_end + 0.02) w.samples.push_back(s);
  if (w.samples.empty()) return w;
  const auto b0 = rec.sim.trajectory->at(t0);
  fusion::ImuState x0;
  x0.t = t0;
  x0.R_world_body = b0.q_world_body.toRotationMatrix();
  x0.p_world_body = b0.p_world_body;
  x0.v_world = b0.v_world;
  w.traj = fusion::PoseTrajectory::from_imu(x0, w.samples, t_end);
  return w;
}

// The radar step as the pipeline runs it: pre-processing, then the tracks (fusion/radar_tracks.hpp).
// The tracker restarts at each pass over the recording (stamps must increase).
void BM_RadarPreprocessTracksWorld(benchmark::State& state) {
  const auto& rec = recording(static_cast<int>(state.range(0)));
  const fusion::RadarPreprocessConfig config;
  const fusion::RadarPreprocessor pre(config, rec.rig.T_body_radar);
  fusion::RadarTracker tracker(config.tracking);
  std::size_t k = 0;
  long relabelled = 0;
  for (auto _ : state) {
    const auto& f = rec.radar[k++ % rec.radar.size()];
    if (k % rec.radar.size() == 1) tracker.reset();
    auto out = pre.process(f.scan, worldtest::imu_at(rec.imu, f.scan.t).gyro);
    relabelled += tracker.update(f.scan, out, pose(f.body) * rec.rig.T_body_radar).reclassified;
    benchmark::DoNotOptimize(out);
  }
  state.counters["reclassified_per_frame"] = double(relabelled) / double(state.iterations());
  state.counters["tracks"] = double(tracker.tracks().size());
}
BENCHMARK(BM_RadarPreprocessTracksWorld)->Arg(0)->Arg(1)->ArgName("traffic")->Unit(benchmark::kMillisecond);

void BM_LidarDeskewRemovalWorld(benchmark::State& state) {
  const auto& rec = recording(static_cast<int>(state.range(0)));
  const fusion::RadarPreprocessor pre(fusion::RadarPreprocessConfig{}, rec.rig.T_body_radar);
  // Inputs prepared outside the loop: the radar frame before each scan and the IMU poses.
  struct Input {
    const worldtest::LidarRecord* lidar;
    const worldtest::RadarRecord* radar;
    fusion::RadarFrame frame;
    fusion::PoseTrajectory traj;
  };
  std::vector<Input> inputs;
  std::size_t r = 0;
  for (const auto& l : rec.lidar) {
    while (r + 1 < rec.radar.size() && rec.radar[r + 1].scan.t <= l.scan.t_end) ++r;
    if (rec.radar[r].scan.t > l.scan.t_end) continue;
    ImuWindow w = imu_window(rec, std::min(l.scan.t_start, rec.radar[r].scan.t) - 0.01, l.scan.t_end);
    if (!w.traj) continue;
    inputs.push_back(
        {&l, &rec.radar[r], pre.process(rec.radar[r].scan, w.samples.front().gyro), std::move(*w.traj)});
  }
  fusion::LidarPreprocessResult out;
  const fusion::DynamicRemovalConfig config;
  std::size_t k = 0;
  long points = 0;
  for (auto _ : state) {
    const auto& in = inputs[k++ % inputs.size()];
    points += static_cast<long>(in.lidar->scan.points.size());
    fusion::preprocess_lidar(in.lidar->scan, in.traj, &in.radar->scan, &in.frame,
                             rec.rig.T_body_lidar, rec.rig.T_body_radar, config, out);
    benchmark::DoNotOptimize(out.filtered.data());
  }
  state.counters["points_per_scan"] = double(points) / double(state.iterations());
}
BENCHMARK(BM_LidarDeskewRemovalWorld)->Arg(0)->Arg(1)->ArgName("traffic")->Unit(benchmark::kMillisecond);

// Deskew plus removal from the radar tracks (the pipeline's path): each scan with the tracker as it
// stood after the latest radar frame before the scan end (copied outside the timed loop).
void BM_LidarDeskewRemovalTracksWorld(benchmark::State& state) {
  const auto& rec = recording(static_cast<int>(state.range(0)));
  const fusion::RadarPreprocessConfig rconfig;
  const fusion::RadarPreprocessor pre(rconfig, rec.rig.T_body_radar);
  fusion::RadarTracker tracker(rconfig.tracking);
  struct Input {
    const worldtest::LidarRecord* lidar;
    fusion::RadarTracker tracks;
    fusion::PoseTrajectory traj;
  };
  std::vector<Input> inputs;
  std::size_t r = 0;
  for (const auto& l : rec.lidar) {
    while (r < rec.radar.size() && rec.radar[r].scan.t <= l.scan.t_end) {
      const auto& f = rec.radar[r++];
      auto frame = pre.process(f.scan, worldtest::imu_at(rec.imu, f.scan.t).gyro);
      tracker.update(f.scan, frame, pose(f.body) * rec.rig.T_body_radar);
    }
    ImuWindow w = imu_window(rec, l.scan.t_start - 0.01, l.scan.t_end);
    if (!w.traj) continue;
    inputs.push_back({&l, tracker, std::move(*w.traj)});
  }
  fusion::LidarPreprocessResult out;
  const fusion::DynamicRemovalConfig config;
  std::size_t k = 0;
  long points = 0, removed = 0;
  for (auto _ : state) {
    const auto& in = inputs[k++ % inputs.size()];
    points += static_cast<long>(in.lidar->scan.points.size());
    fusion::preprocess_lidar(in.lidar->scan, in.traj, in.tracks, rec.rig.T_body_lidar, config, out);
    removed += static_cast<long>(out.removal.n_removed);
    benchmark::DoNotOptimize(out.filtered.data());
  }
  state.counters["points_per_scan"] = double(points) / double(state.iterations());
  state.counters["removed_per_scan"] = double(removed) / double(state.iterations());
}
BENCHMARK(BM_LidarDeskewRemovalTracksWorld)->Arg(0)->Arg(1)->ArgName("traffic")->Unit(benchmark::kMillisecond);

}  // namespace
