// Pre-processing speed (issue 5 targets): radar pre-processing per frame (a few hundred points,
// <= 1 ms) and LiDAR deskew + dynamic removal per VLP-16 scan (28.9 k points, <= 3 ms).
#include <benchmark/benchmark.h>

#include "fusion/deskew.hpp"
#include "fusion/dynamic_removal.hpp"
#include "fusion/lidar_features.hpp"
#include "fusion/radar_segmentation.hpp"
#include "motions.hpp"
#include "synthetic.hpp"

namespace afrlio::fusion {
namespace {

Eigen::Isometry3d mount(double x, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, 0.0, z);
  return T;
}

sensors::RadarScan radar_frame() {
  std::mt19937_64 rng(1);
  test::RadarSceneConfig sc;
  sc.n_static = 240;
  sc.n_pedestrians = 8;
  sc.n_cars = 2;
  sc.n_clutter = 15;
  sc.n_ghosts = 5;
  sensors::RadarScan scan = test::radar_scene(Eigen::Vector3d(2.0, 0.1, 0.0), sc, rng, nullptr);
  scan.t = 10.0;
  return scan;
}

void BM_RadarPreprocess(benchmark::State& state) {
  const sensors::RadarScan scan = radar_frame();
  const RadarPreprocessor pre({}, mount(0.3, 0.3));
  for (auto _ : state) {
    RadarFrame f = pre.process(scan, Eigen::Vector3d(0, 0, 0.1));
    benchmark::DoNotOptimize(f);
  }
  state.counters["points"] = static_cast<double>(scan.points.size());
}
BENCHMARK(BM_RadarPreprocess)->Unit(benchmark::kMillisecond);

// A closed courtyard so that every one of the 1808 x 16 beams returns, with walking people.
struct LidarCase {
  sensors::LidarScan scan;
  PoseTrajectory traj;
  sensors::RadarScan radar;
  std::vector<int> indices, cluster;
  std::vector<double> speed;
  RadarFrame frame;
};

LidarCase lidar_case() {
  test::Scene s;
  s.ground_z = 0.0;
  s.boxes.push_back(test::static_box({-40, -30, 0}, {60, -29, 80}, 1));
  s.boxes.push_back(test::static_box({-40, 29, 0}, {60, 30, 80}, 2));
  s.boxes.push_back(test::static_box({-41, -30, 0}, {-40, 30, 80}, 3));
  s.boxes.push_back(test::static_box({60, -30, 0}, {61, 30, 80}, 4));
  LidarCase c;
  const double t0 = 1.0;
  const test::Motion m = test::circle(20.0, 2.0, 0.3);
  const Eigen::Isometry3d T_bl = mount(0.0, 0.4), T_br = mount(0.3, 0.3);
  c.radar.t = t0 + 0.06;
  const Eigen::Isometry3d T_rw = (test::T_world_body(m, c.radar.t) * T_br).inverse();
  for (int k = 0; k < 8; ++k) {
    test::Box b;
    const double x = 6.0 + 3.0 * k, y = (k % 2 ? 1 : -1) * (1.0 + 0.5 * k);
    const double vy = k % 2 ? -1.4 : 1.4;
    b.lo = Eigen::Vector3d(x - 0.3, y - 0.3, 0.0);
    b.hi = Eigen::Vector3d(x + 0.3, y + 0.3, 1.8);
    b.velocity = Eigen::Vector3d(0.0, vy, 0.0);
    b.id = 100 + k;
    s.boxes.push_back(b);
    // Three radar detections on each front face, in the radar frame at the radar stamp.
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d x_r = T_rw * Eigen::Vector3d(x - 0.3, y + vy * c.radar.t, 0.5 + 0.4 * j);
      sensors::RadarPoint p;
      p.x = static_cast<float>(x_r.x());
      p.y = static_cast<float>(x_r.y());
      p.z = static_cast<float>(x_r.z());
      c.indices.push_back(static_cast<int>(c.radar.points.size()));
      c.radar.points.push_back(p);
      c.cluster.push_back(k);
      c.speed.push_back(vy * x_r.normalized().y());
    }
  }
  // Static returns of the courtyard and some clutter, then the radar pipeline's own segmentation.
  std::mt19937_64 rng(2);
  const Eigen::Isometry3d T_wr = T_rw.inverse();
  const Eigen::Vector3d v_radar = T_wr.linear().transpose() * m.v(c.radar.t);
  for (int added = 0; added < 250;) {
    const Eigen::Vector3d d = test::radar_direction(rng);
    const test::Hit h = test::cast(s, T_wr.translation(), T_wr.linear() * d, c.radar.t);
    if (!(h.range < 150.0) || h.id >= 100) continue;
    c.radar.points.push_back(test::radar_point(d * h.range, Eigen::Vector3d::Zero(), v_radar, 0.05, rng));
    ++added;
  }
  c.frame = RadarPreprocessor({}, T_br).process(c.radar, Eigen::Vector3d(0, 0, 0.1));
  c.scan = test::vlp16_scan(s, [&](double t) { return test::T_world_body(m, t) * T_bl; }, t0, 0.03, rng,
                            nullptr, 1808, 200.0);
  const auto imu = test::imu_samples(m, t0 - 0.1, t0 + 0.15, 200.0);
  c.traj = PoseTrajectory::from_imu(test::state_at(m, t0 - 0.05), imu, c.scan.t_end);
  return c;
}

void BM_LidarDeskewAndDynamicRemoval(benchmark::State& state) {
  const LidarCase c = lidar_case();
  const Eigen::Isometry3d T_bl = mount(0.0, 0.4), T_br = mount(0.3, 0.3);
  LidarPreprocessResult out;
  for (auto _ : state) {
    preprocess_lidar(c.scan, c.traj, &c.radar, &c.frame, T_bl, T_br, {}, out);
    benchmark::DoNotOptimize(out.filtered.data());
  }
  state.counters["points"] = static_cast<double>(c.scan.points.size());
  state.counters["removed"] = static_cast<double>(out.removal.n_removed);
  state.counters["radar_dynamic"] = static_cast<double>(out.radar_dynamic.size());
}
BENCHMARK(BM_LidarDeskewAndDynamicRemoval)->Unit(benchmark::kMillisecond);

void BM_LidarDeskew(benchmark::State& state) {
  const LidarCase c = lidar_case();
  std::vector<sensors::LidarPoint> deskewed;
  for (auto _ : state) {
    deskew_scan(c.scan, c.traj, mount(0.0, 0.4), deskewed);
    benchmark::DoNotOptimize(deskewed.data());
  }
}
BENCHMARK(BM_LidarDeskew)->Unit(benchmark::kMillisecond);

void BM_LidarFeatures(benchmark::State& state) {
  const LidarCase c = lidar_case();
  for (auto _ : state) {
    LidarFeatures f = extract_features(c.scan.points, {});
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_LidarFeatures)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace afrlio::fusion
