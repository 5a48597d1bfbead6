#include "tests/render/run_folder.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "tools/io/pcd.hpp"
#include "tools/scenario/loader.hpp"

namespace afrlio::tests {

const char* const kSyntheticScenario = R"(name: synthetic_render
description: "render tests"
duration: 100
seed: 3
world:
  ground: {size: [400, 120]}
  boxes:
    - {center: [-40, 20, 4], size: [16, 8, 8]}
    - {center: [0, -22, 5], size: [12, 10, 10], yaw_deg: 30}
  cylinders:
    - {center: [-20, -8, 2], radius: 0.3, height: 4}
  tunnels:
    - {from: [40, 0], to: [70, 0], width: 10, height: 6}
  smoke:
    - {center: [10, 0, 3], size: [20, 20, 6], extinction: 0.4, start: 5, end: 60}
  actors:
    - {shape: box, size: [0.6, 0.6, 1.8], waypoints: [[-60, 6], [-30, 6]], speed: 1.4, loop: true}
trajectory:
  waypoints: [[-80, 0], [120, 0]]
  speed: 2.0
)";

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

}  // namespace

SyntheticTruth write_run_folder(const std::filesystem::path& dir, const SyntheticRun& cfg) {
  SyntheticTruth truth;
  const int n = cfg.frames;
  truth.first_radar = static_cast<int>(cfg.radar_from * n);
  truth.first_lidar_again = static_cast<int>(cfg.radar_to * n);
  const int degraded_from = static_cast<int>(cfg.degraded_from * n);
  const int degraded_to = static_cast<int>(cfg.degraded_to * n);
  const int diverge_from = static_cast<int>(0.7 * n);

  std::ostringstream timeline, gps;
  timeline << "t,mode,gt_lidar_degraded,degradation_score,n_lidar,n_lidar_removed,n_radar_static,"
              "n_radar_dynamic,n_radar_noise,ego_velocity_error,gps_available,gps_outlier_gt,"
              "gps_lambda,gps_class,gps_weight,position_error,extra_column\n";
  gps << "t,x,y,z,class,weight,lambda,outlier_gt\n";
  tools::Trajectory odometry;
  for (int k = 0; k < n; ++k) {
    const double t = 0.1 * k;
    const double x = -80.0 + cfg.speed * t;
    const double amplitude = cfg.straight ? 0.0 : 6.0;
    const double y = amplitude * std::sin(2.0 * M_PI * (x + 80.0) / 80.0);
    tools::StampedPose gt;
    gt.t = t;
    gt.p_world_body = {x, y, 0.3};
    const double yaw = std::atan(amplitude * 2.0 * M_PI / 80.0 * std::cos(2.0 * M_PI * (x + 80.0) / 80.0));
    gt.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    tools::StampedPose est = gt;
    est.p_world_body.y() += cfg.lateral_offset + cfg.error_bump * std::exp(-0.5 * std::pow((k - 0.8 * n) / 10.0, 2));
    if (cfg.diverge && k >= diverge_from) est.p_world_body.y() += 2.0 * (k - diverge_from);
    const Eigen::Vector3d p_est_world = est.p_world_body;  // before the frame change
    const Eigen::AngleAxisd R_est_world(cfg.est_yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ());
    est.p_world_body = R_est_world * est.p_world_body +
                       Eigen::Vector3d(cfg.est_shift.x(), cfg.est_shift.y(), 0.0);
    est.q_world_body = Eigen::Quaterniond(R_est_world) * est.q_world_body;
    tools::StampedPose odo = est;
    odo.p_world_body.y() -= 0.8;
    truth.groundtruth.push_back(gt);
    truth.estimate.push_back(est);
    odometry.push_back(odo);
    const bool radar = k >= truth.first_radar && k < truth.first_lidar_again;
    truth.modes.push_back(radar ? tools::OdometryMode::kRadar : tools::OdometryMode::kLidar);
    const bool degraded = k >= degraded_from && k < degraded_to;
    const bool fix = k % 2 == 0 && !(x > 40.0 && x < 70.0);  // 5 Hz, none in the tunnel
    // The test statistic grows near the tunnel portals (multipath).
    const double portal = std::min(std::abs(x - 40.0), std::abs(x - 70.0));
    const double lambda = 3.0 + 0.5 * (k % 7) + (portal < 6.0 ? 40.0 : 0.0);
    const std::string cls = !fix ? "none" : lambda > 22.46 ? "abnormal" : lambda > 12.59 ? "uncertain" : "normal";
    const double weight = !fix ? NAN : cls == "abnormal" ? 0.0 : cls == "uncertain" ? 0.5 : 1.0;
    const double error = (p_est_world - gt.p_world_body).norm();
    timeline << num(t) << "," << (radar ? "radar" : "lidar") << "," << (degraded ? 1 : 0) << ","
             << (degraded ? "0.9" : "0.1") << ",1000,10,80,5,3," << (radar ? "0.05" : "nan") << ","
             << (fix ? 1 : 0) << ",0," << (fix ? num(lambda) : "") << "," << cls << ","
             << (fix ? num(weight) : "nan") << "," << num(error) << ",7\n";
    if (fix) {
      const double bias = portal < 6.0 ? 4.0 : 0.0;
      gps << num(t) << "," << num(x + 0.2 * std::sin(k)) << "," << num(y + bias + 0.2 * std::cos(k))
          << ",1.1," << cls << "," << num(weight) << "," << num(lambda) << ","
          << (portal < 6.0 ? 1 : 0) << "\n";
    }
  }
  write_file(dir / "scenario.yaml", kSyntheticScenario);
  tools::write_tum(dir / "groundtruth.tum", truth.groundtruth);
  tools::write_tum(dir / "estimate.tum", truth.estimate);
  tools::write_tum(dir / "odometry.tum", odometry);
  write_file(dir / "timeline.csv", timeline.str());
  write_file(dir / "gps.csv", gps.str());
  write_file(dir / "metrics.json",
             "{\n  \"scenario\": \"synthetic_render\", \"method\": \"afrlio\", \"gps\": \"" +
                 cfg.gps_policy + "\", \"seed\": 3,\n  \"duration_s\": " + num(0.1 * (n - 1)) +
                 ", \"frames\": " + std::to_string(n) +
                 ", \"ape_rmse_m\": 0.3, \"failed\": false,\n"
                 "  \"gps_thresholds\": {\"t_min\": 12.59, \"t_max\": 22.46}\n}\n");

  if (cfg.scene_points) {
    tools::PcdTable pcd;
    pcd.fields = {{"x", tools::PcdType::kF32}, {"y", tools::PcdType::kF32},
                  {"z", tools::PcdType::kF32}, {"label", tools::PcdType::kU8}};
    const auto add = [&](double x, double y, double z, int label) {
      pcd.values.insert(pcd.values.end(), {x, y, z, static_cast<double>(label)});
    };
    // Static: the walls of the first box and the ground along the path (a fixed pattern).
    for (int k = 0; k < n; ++k) {
      for (int j = 0; j < cfg.points_per_frame; ++j) {
        const double u = std::fmod(0.618034 * (k * cfg.points_per_frame + j), 1.0);
        const double x = -80.0 + cfg.speed * 0.1 * k + 20.0 * (u - 0.5);
        add(x, -12.0 + 24.0 * std::fmod(0.414214 * j, 1.0), 0.0, 0);
      }
    }
    for (int j = 0; j < 400; ++j) add(-48.0 + 16.0 * (j % 20) / 19.0, 16.0, 8.0 * (j / 20) / 19.0, 0);
    // A walking person (dynamic) and a radar cluster on the box.
    truth.dynamic_cluster = {-45.0, 6.0, 0.9};
    for (int j = 0; j < 300; ++j)
      add(-45.0 + 0.3 * std::sin(j), 6.0 + 0.3 * std::cos(j), 0.9 + 0.8 * std::sin(0.37 * j), 1);
    for (int j = 0; j < 60; ++j) add(10.0 + 2.0 * std::sin(j), 2.0 * std::cos(j), 1.5, 2);  // smoke
    truth.radar_cluster = {-20.0, -8.0, 2.0};
    for (int j = 0; j < 40; ++j)
      add(-20.0 + 0.4 * std::sin(j), -8.0 + 0.4 * std::cos(j), 2.0 + 0.5 * std::sin(0.5 * j), 3);
    tools::write_pcd(dir / "scene_points.pcd", pcd);
  }
  return truth;
}

SyntheticTruth write_run_folder_for_scenario(const std::filesystem::path& dir,
                                             const std::filesystem::path& scenario) {
  const tools::Scenario sc = tools::load_scenario(scenario);
  std::filesystem::copy_file(scenario, dir / "scenario.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  SyntheticTruth truth;
  const auto& w = sc.trajectory.waypoints;
  const double step = 0.1 * sc.trajectory.speed;
  double t = 0.0;
  for (std::size_t i = 1; i < w.size(); ++i) {
    const Eigen::Vector2d d = w[i] - w[i - 1];
    const double yaw = std::atan2(d.y(), d.x());
    for (double s = 0.0; s < d.norm(); s += step, t += 0.1) {
      tools::StampedPose p;
      p.t = t;
      const Eigen::Vector2d q = w[i - 1] + s * d.normalized();
      p.p_world_body = {q.x(), q.y(), sc.trajectory.body_height};
      p.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
      truth.groundtruth.push_back(p);
      p.p_world_body += 0.3 * Eigen::Vector3d(-std::sin(yaw), std::cos(yaw), 0.0);
      truth.estimate.push_back(p);
    }
  }
  const int n = static_cast<int>(truth.groundtruth.size());
  truth.first_radar = 2 * n / 5;
  truth.first_lidar_again = 3 * n / 5;
  std::ostringstream timeline;
  timeline << "t,mode,gt_lidar_degraded,position_error,gps_lambda,gps_weight,gps_class\n";
  for (int k = 0; k < n; ++k) {
    const bool radar = k >= truth.first_radar && k < truth.first_lidar_again;
    truth.modes.push_back(radar ? tools::OdometryMode::kRadar : tools::OdometryMode::kLidar);
    timeline << num(truth.groundtruth[static_cast<std::size_t>(k)].t) << "," << (radar ? "radar" : "lidar")
             << "," << (radar ? 1 : 0) << ",0.3,nan,nan,none\n";
  }
  tools::write_tum(dir / "groundtruth.tum", truth.groundtruth);
  tools::write_tum(dir / "estimate.tum", truth.estimate);
  write_file(dir / "timeline.csv", timeline.str());
  write_file(dir / "metrics.json", "{\"scenario\": \"" + sc.name +
                                       "\", \"method\": \"afrlio\", \"gps\": \"off\", \"ape_rmse_m\": null}\n");
  return truth;
}

}  // namespace afrlio::tests
