#include "odometry_harness.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include <Eigen/Geometry>

#include "sim/trajectory.hpp"
#include "sim/world.hpp"

namespace afrlio::odometry_test {
namespace {

bool finite_pose(const Eigen::Isometry3d& T) { return T.matrix().allFinite(); }

sensors::SensorsConfig sensors_without_gps() {
  sensors::SensorsConfig s;
  s.gps.enabled = false;
  return s;
}

sim::BoxConfig box(double x, double y, double z, double sx, double sy, double sz, double yaw = 0.0) {
  sim::BoxConfig b;
  b.center = Eigen::Vector3d(x, y, z);
  b.size = Eigen::Vector3d(sx, sy, sz);
  b.yaw_deg = yaw;
  return b;
}

sim::CylinderConfig pole(double x, double y, double radius, double height) {
  sim::CylinderConfig c;
  c.center = Eigen::Vector3d(x, y, height / 2.0);
  c.radius = radius;
  c.height = height;
  return c;
}

// What every gate scene sets the same way: GPS off, the seed, the simulated seconds, the ground's
// [x, y] extent (centred on the origin; at least 100 m past the path, so the sensors never see
// the end of the world) and the robot's path; the caller adds the world's bodies.
Scene gate_scene(const char* name, std::uint64_t seed, double duration, const Eigen::Vector2d& ground,
                 std::vector<Eigen::Vector2d> waypoints, double speed) {
  Scene s;
  s.name = name;
  s.sensors = sensors_without_gps();
  s.seed = seed;
  s.duration = duration;
  s.world.ground.size = ground;
  s.trajectory.waypoints = std::move(waypoints);
  s.trajectory.speed = speed;
  return s;
}

}  // namespace

const char* method_name(fusion::Method method) {
  switch (method) {
    case fusion::Method::kAfrlio: return "afrlio";
    case fusion::Method::kLio: return "lio";
    case fusion::Method::kRio: return "rio";
    case fusion::Method::kLrio: return "lrio";
  }
  return "?";
}

std::vector<MethodResult> run_scene(const Scene& scene, const RunOptions& options) {
  sim::WorldOptions wopt;
  wopt.threads = options.world_threads;
  const sim::World world(scene.world, wopt);
  const sim::Trajectory trajectory(scene.trajectory);
  sim::Bridge bridge(world, trajectory, scene.sensors, scene.seed, scene.duration);
  const sim::SensorRig& rig = bridge.rig();
  const fusion::Extrinsics extrinsics{rig.T_body_lidar, rig.T_body_radar};

  std::vector<std::unique_ptr<fusion::Odometry>> odometry;
  std::vector<MethodResult> results;
  for (fusion::Method m : options.methods) {
    fusion::OdometryConfig config = options.config;
    config.method = m;
    odometry.push_back(std::make_unique<fusion::Odometry>(config, extrinsics));
    results.emplace_back();
    results.back().method = m;
  }

  sim::SensorEvent event;
  fusion::LidarFrameReport lidar_report;
  fusion::RadarFrameReport radar_report;
  while (bridge.next(event)) {
    if (options.hook && !options.hook(event)) continue;
    for (std::size_t k = 0; k < odometry.size(); ++k) {
      fusion::Odometry& o = *odometry[k];
      MethodResult& r = results[k];
      switch (event.kind) {
        case sim::SensorKind::kImu: o.add_imu(event.imu); break;
        case sim::SensorKind::kRadar: {
          const auto e = o.add_radar(event.radar, &radar_report);
          if (e && !finite_pose(e->T_world_body)) r.all_finite = false;
          if (radar_report.update_applied) ++r.radar_frames_with_update;
          break;
        }
        case sim::SensorKind::kLidar: {
          const auto e = o.add_lidar(event.lidar, &lidar_report);
          r.map_memory_bytes = o.map_memory_bytes();
          r.max_map_memory_bytes = std::max(r.max_map_memory_bytes, r.map_memory_bytes);
          if (!e || !e->valid) break;
          Frame f;
          f.t = e->t;
          f.T_est = e->T_world_body;
          f.T_true = trajectory.at(e->t).T_world_body();
          f.mode = e->mode;
          f.truth_degraded = event.lidar_degradation.degraded;
          f.truth_smoke = event.lidar_degradation.smoke;
          f.truth_geometry = event.lidar_degradation.geometry;
          f.truth_min_eigenvalue = event.lidar_degradation.min_eigenvalue;
          f.report = lidar_report;
          f.map_bytes = r.map_memory_bytes;
          f.report.removed.clear();
          f.finite = finite_pose(e->T_world_body) && e->v_world.allFinite() && e->pose_cov.allFinite();
          if (!f.finite) r.all_finite = false;
          if (options.verbose) {
            const Eigen::Isometry3d T0 = r.frames.empty() ? f.T_true * f.T_est.inverse()
                                                          : r.frames.front().T_true * r.frames.front().T_est.inverse();
            const Eigen::Vector3d e_world = (T0 * f.T_est).translation() - f.T_true.translation();
            const Eigen::Vector3d e_body = f.T_true.linear().transpose() * e_world;
            const double err = e_world.norm();
            const Eigen::AngleAxisd aa(f.T_true.linear().transpose() * (T0 * f.T_est).linear());
            const Eigen::Vector3d rot = aa.axis() * aa.angle() * 180.0 / 3.14159265358979;
            const Eigen::Vector3d dv = f.T_true.linear().transpose() *
                                       (T0.linear() * e->v_world - trajectory.at(e->t).v_world);
            std::fprintf(stderr,
                         "%-6s t %6.2f mode %c truth %c%c%c ev %.4f | pts %6zu ds %5zu near %.3f feat %.3f match %.2f "
                         "eig %.4f score %.2f deg %d upd %d | err %.3f body %+.3f %+.3f %+.3f rot %+.2f %+.2f %+.2f"
                         " dv %+.3f %+.3f %+.3f\n",
                         method_name(r.method), f.t, f.mode == fusion::Mode::kLidar ? 'L' : 'R',
                         f.truth_degraded ? 'D' : '.', f.truth_smoke ? 's' : '.', f.truth_geometry ? 'g' : '.',
                         f.truth_min_eigenvalue, f.report.points_in - f.report.points_dropped,
                         f.report.points_used, f.report.near_ratio, f.report.feature_ratio, f.report.match_ratio,
                         f.report.min_normalized_eigenvalue, f.report.degradation_score, f.report.degraded ? 1 : 0,
                         f.report.update_applied ? 1 : 0, err, e_body.x(), e_body.y(), e_body.z(), rot.x(), rot.y(), rot.z(),
                         dv.x(), dv.y(), dv.z());
          }
          r.frames.push_back(std::move(f));
          break;
        }
        case sim::SensorKind::kGnss: break;
      }
    }
  }
  for (std::size_t k = 0; k < odometry.size(); ++k) results[k].counters = odometry[k]->counters();
  return results;
}

double ape_rmse(const std::vector<Frame>& frames) {
  if (frames.size() < 3) throw std::invalid_argument("ape_rmse: fewer than 3 frames");
  Eigen::Matrix3Xd est(3, frames.size()), ref(3, frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    est.col(i) = frames[i].T_est.translation();
    ref.col(i) = frames[i].T_true.translation();
  }
  const Eigen::Matrix4d T = Eigen::umeyama(est, ref, false);
  double sq = 0.0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Eigen::Vector3d p = T.topLeftCorner<3, 3>() * est.col(i) + T.topRightCorner<3, 1>();
    sq += (p - ref.col(i)).squaredNorm();
  }
  return std::sqrt(sq / double(frames.size()));
}

double end_drift(const std::vector<Frame>& frames) {
  if (frames.empty()) throw std::invalid_argument("end_drift: no frames");
  const Eigen::Isometry3d T0 = frames.front().T_true * frames.front().T_est.inverse();
  return ((T0 * frames.back().T_est).translation() - frames.back().T_true.translation()).norm();
}

double path_length(const std::vector<Frame>& frames) {
  double s = 0.0;
  for (std::size_t i = 1; i < frames.size(); ++i)
    s += (frames[i].T_true.translation() - frames[i - 1].T_true.translation()).norm();
  return s;
}

Scene clear_scene() {
  // campus_static in spirit: a static street past buildings and poles, no moving actors.
  Scene s = gate_scene("clear", 11, 50.0, {300.0, 300.0},
                       {{0, 0}, {60, 0}, {100, 0}, {100, 40}, {60, 42}, {20, 40}}, 2.0);
  s.world.boxes = {box(30, 25, 6, 40, 14, 12), box(30, -25, 5, 40, 14, 10), box(85, 25, 8, 24, 20, 16),
                   box(85, -25, 4, 24, 18, 8, 10), box(60, 60, 7, 50, 12, 14), box(60, -60, 7, 50, 12, 14),
                   box(120, 0, 5, 10, 40, 10)};
  s.world.cylinders = {pole(10, 8, 0.3, 4), pole(20, 8, 0.3, 4), pole(40, 8, 0.3, 4), pole(60, 8, 0.3, 4),
                       pole(10, -8, 0.5, 6), pole(50, -8, 0.5, 6), pole(100, 40, 0.5, 6), pole(100, -40, 0.5, 6)};
  return s;
}

Scene smoke_scene() {
  // smoke_field: a Jackal at 2 m/s crosses a dense smoke field (x 50..100 m) between buildings.
  Scene s = gate_scene("smoke", 17, 64.0, {500.0, 200.0}, {{0, 0}, {150, 0}}, 2.0);
  s.world.boxes = {box(20, 15, 4, 30, 8, 8),  box(20, -15, 4, 30, 8, 8),  box(75, 16, 5, 40, 8, 10),
                   box(75, -16, 5, 40, 8, 10), box(135, 15, 4, 30, 8, 8), box(135, -15, 4, 30, 8, 8)};
  s.world.cylinders = {pole(60, 5, 0.4, 3), pole(90, -5, 0.4, 3)};
  sim::SmokeConfig smoke;
  smoke.center = Eigen::Vector3d(75, 0, 4);
  smoke.size = Eigen::Vector3d(50, 40, 8);
  smoke.extinction = 0.6;
  smoke.start = 0.0;
  s.world.smoke = {smoke};
  return s;
}

Scene tunnel_scene() {
  // A 120 m plain tunnel (no pillars, niches or lamps) between two stretches with buildings.
  Scene s = gate_scene("tunnel", 23, 56.0, {700.0, 200.0}, {{-10, 0}, {210, 0}}, 4.0);
  s.world.boxes = {box(5, 14, 4, 20, 8, 8),     box(15, -14, 3, 14, 6, 6),  box(30, 12, 5, 6, 6, 10),
                   box(185, 14, 4, 20, 8, 8),   box(175, -14, 3, 14, 6, 6), box(200, 10, 5, 6, 6, 10)};
  s.world.cylinders = {pole(25, -6, 0.3, 4), pole(170, 6, 0.3, 4), pole(190, -6, 0.3, 4)};
  sim::TunnelConfig tunnel;
  tunnel.from = Eigen::Vector2d(40, 0);
  tunnel.to = Eigen::Vector2d(160, 0);
  tunnel.width = 10.0;
  tunnel.height = 6.0;
  tunnel.feature = sim::TunnelFeature::kNone;
  s.world.tunnels = {tunnel};
  return s;
}

Scene highway_scene() {
  // 1 km of straight road at 15 m/s with boxes every 25 m on alternating sides.
  // 76 s: 2 s start, 6 s to 15 m/s, then 1 km and more.
  Scene s = gate_scene("highway", 31, 76.0, {2300.0, 200.0}, {{0, 0}, {1050, 0}}, 15.0);
  for (int i = 0; i < 44; ++i) {
    const double x = -20.0 + 25.0 * i;
    const double y = (i % 2 == 0 ? 1.0 : -1.0) * (10.0 + (i % 3));
    s.world.boxes.push_back(box(x, y, 3, 6, 4, 6, 15.0 * (i % 4)));
  }
  s.trajectory.max_accel = 2.5;
  return s;
}

Scene far_wall_scene() {
  // tunnel_gnss's open road before the portal in miniature: building rows along both sides
  // (normals across the road) and one wide wall across the road 50-80 m ahead, the only surface
  // facing along it. A VLP-16 samples that wall along its rings, 1.7-2.8 m apart: no five scan
  // points of it make a plane, yet the truth (every return's normal) is well above 0.01 along
  // the road (fusion/degeneracy_evidence.hpp).
  Scene s = gate_scene("far_wall", 41, 14.0, {400.0, 200.0}, {{0, 0}, {30, 0}}, 3.0);
  s.world.boxes = {box(30, 14, 6, 100, 8, 12), box(30, -14, 6, 100, 8, 12), box(82, 0, 15, 4, 60, 30)};
  return s;
}

}  // namespace afrlio::odometry_test
