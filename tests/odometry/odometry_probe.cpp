// Development probe (not a test): runs one gate scene with the chosen methods and prints one line
// per LiDAR frame and the accuracy of each method.
//   odometry_probe <clear|smoke|tunnel|highway|far_wall|FILE.yaml> [duration] [methods...] [-v]
#include <cstdio>
#include <cstring>
#include <string>

#include "odometry_harness.hpp"
#include "sim/trajectory.hpp"
#include "tools/scenario/loader.hpp"

using namespace afrlio;
using namespace afrlio::odometry_test;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <clear|smoke|tunnel|highway|far_wall> [duration] [lio|rio|lrio|afrlio ...] [-v]\n", argv[0]);
    return 2;
  }
  const std::string name = argv[1];
  Scene scene = name == "smoke" ? smoke_scene() : name == "tunnel" ? tunnel_scene()
              : name == "highway" ? highway_scene() : name == "far_wall" ? far_wall_scene() : clear_scene();
  if (name.size() > 5 && name.ends_with(".yaml")) {  // a scenario file
    const tools::Scenario sc = tools::load_scenario(name);
    scene = Scene{sc.name, sc.world, sc.trajectory, sc.sensors, sc.seed, sc.duration};
  }
  RunOptions options;
  bool truth_deskew = false;
  double lidar_off_after = 1e9;  // empty every LiDAR scan after this time (IMU dead reckoning)
  options.methods.clear();
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-v") options.verbose = true;
    else if (a == "--no-deskew") options.config.lidar_input.deskew = false;
    else if (a == "--truth-deskew") truth_deskew = true;
    else if (a.rfind("--lidar-off-after=", 0) == 0) lidar_off_after = std::stod(a.substr(18));
    else if (a == "--no-firstwins") options.config.lidar_input.map_first_wins = false;
    else if (a == "--firstwins") options.config.lidar_input.map_first_wins = true;
    else if (a == "--centroids") options.config.lidar_input.keep_measured_points = false;
    else if (a.rfind("--mapleaf=", 0) == 0) options.config.lidar_map.leaf_size = std::stod(a.substr(10));
    else if (a.rfind("--scanleaf=", 0) == 0) options.config.lidar_input.scan_leaf_size = std::stod(a.substr(11));
    else if (a.rfind("--lidar-noise=", 0) == 0) scene.sensors.lidar.range_noise = std::stod(a.substr(14));
    else if (a.rfind("--imu-scale=", 0) == 0) {
      const double k = std::stod(a.substr(12));
      scene.sensors.imu.gyro_noise_density *= k;
      scene.sensors.imu.accel_noise_density *= k;
      scene.sensors.imu.gyro_bias_walk *= k;
      scene.sensors.imu.accel_bias_walk *= k;
    }
    else if (a.rfind("--near=", 0) == 0) options.config.degradation.max_near_ratio = std::stod(a.substr(7));
    else if (a == "--deg-map") options.config.degeneracy_from_scan = false;
    else if (a == "--deg-scan-only") {  // the scan-only k = 5 scatter, unweighted (before issue 6's far-wall fix)
      options.config.degeneracy_wide_neighbours = 0;
      options.config.degeneracy_weight_by_returns = false;
      options.config.degeneracy_map_assist = false;
    }
    else if (a == "--deg-map-assist") options.config.degeneracy_map_assist = true;
    else if (a == "--no-leaf-fit") options.config.degeneracy_leaf_fit = false;
    else if (a.rfind("--deg-stride=", 0) == 0) options.config.degeneracy_stride = std::stoi(a.substr(13));
    else if (a == "--no-keep-scan-only") options.config.degeneracy_keep_scan_only = false;
    else if (a.rfind("--deg-max-returns=", 0) == 0) options.config.degeneracy_max_returns = std::stod(a.substr(18));
    else if (a == "--deg-unweighted") options.config.degeneracy_weight_by_returns = false;
    else if (a.rfind("--deg-wide=", 0) == 0) options.config.degeneracy_wide_neighbours = std::stoi(a.substr(11));
    else if (a.rfind("--recover=", 0) == 0) options.config.degradation.frames_to_recover = std::stoi(a.substr(10));
    else if (a.rfind("--degrade=", 0) == 0) options.config.degradation.frames_to_degrade = std::stoi(a.substr(10));
    else if (a == "--no-planevar") options.config.lidar_plane_uncertainty = false;
    else if (a.rfind("--degplanarity=", 0) == 0) options.config.degeneracy_min_planarity = std::stod(a.substr(15));
    else if (a.rfind("--planarity=", 0) == 0) options.config.lidar_min_planarity = std::stod(a.substr(12));
    else if (a.rfind("--elev=", 0) == 0) options.config.point_to_plane.min_elevation_spread = std::stod(a.substr(7)) * 3.14159265358979 / 180.0;
    else if (a.rfind("--k=", 0) == 0) options.config.point_to_plane.neighbours = std::stoi(a.substr(4));
    else if (a.rfind("--maxrange=", 0) == 0) options.config.lidar_input.max_range = std::stod(a.substr(11));
    else if (a.rfind("--nbdist=", 0) == 0) options.config.point_to_plane.max_neighbour_distance = std::stod(a.substr(9));
    else if (a.rfind("--maxplane=", 0) == 0) options.config.point_to_plane.max_plane_distance = std::stod(a.substr(11));
    else if (a.rfind("--bawalk=", 0) == 0) options.config.imu_noise.accel_bias_walk = std::stod(a.substr(9));
    else if (a.rfind("--basigma=", 0) == 0) options.config.init.accel_bias_sigma = std::stod(a.substr(10));
    else if (a.rfind("--bgwalk=", 0) == 0) options.config.imu_noise.gyro_bias_walk = std::stod(a.substr(9));
    else if (a.rfind("--anoise=", 0) == 0) options.config.imu_noise.accel_noise_density = std::stod(a.substr(9));
    else if (a.rfind("--eig=", 0) == 0) options.config.degradation.min_normalized_eigenvalue = std::stod(a.substr(6));
    else if (a.rfind("--match=", 0) == 0) options.config.degradation.min_match_ratio = std::stod(a.substr(8));
    else if (a == "lio") options.methods.push_back(fusion::Method::kLio);
    else if (a == "rio") options.methods.push_back(fusion::Method::kRio);
    else if (a == "lrio") options.methods.push_back(fusion::Method::kLrio);
    else if (a == "afrlio") options.methods.push_back(fusion::Method::kAfrlio);
    else scene.duration = std::stod(a);
  }
  const sim::Trajectory truth(scene.trajectory);
  const Eigen::Isometry3d T_body_lidar = sim::SensorRig::from(scene.sensors).T_body_lidar;
  if (lidar_off_after < 1e9) {
    options.hook = [lidar_off_after](sim::SensorEvent& e) {
      if (e.kind == sim::SensorKind::kLidar && e.lidar.t_end > lidar_off_after) e.lidar.points.clear();
      return true;
    };
  }
  if (truth_deskew) {
    // Oracle: every point moved to the LiDAR frame at the scan end with the true motion.
    options.hook = [&](sim::SensorEvent& e) {
      if (e.kind != sim::SensorKind::kLidar) return true;
      const Eigen::Isometry3d T_end_inv = (truth.at(e.lidar.t_end).T_world_body() * T_body_lidar).inverse();
      const float span = static_cast<float>(e.lidar.t_end - e.lidar.t_start);
      for (auto& p : e.lidar.points) {
        const Eigen::Isometry3d T = T_end_inv * truth.at(e.lidar.t_start + p.time).T_world_body() * T_body_lidar;
        const Eigen::Vector3d y = T * Eigen::Vector3d(p.x, p.y, p.z);
        p.x = float(y.x()), p.y = float(y.y()), p.z = float(y.z());
        p.time = span;
      }
      return true;
    };
  }
  if (options.methods.empty()) options.methods = {fusion::Method::kLio, fusion::Method::kAfrlio};
  const auto results = run_scene(scene, options);
  for (const auto& r : results) {
    std::size_t radar_frames = 0, truth_deg = 0;
    for (const auto& f : r.frames) radar_frames += f.mode == fusion::Mode::kRadar, truth_deg += f.truth_degraded;
    std::printf("%-6s frames %zu  length %.1f m  APE %.3f m  end drift %.3f m (%.2f%%)  radar-mode frames %zu  "
                "truth-degraded %zu  switches %llu  finite %d  map %.1f MB\n",
                method_name(r.method), r.frames.size(), path_length(r.frames), ape_rmse(r.frames),
                end_drift(r.frames), 100.0 * end_drift(r.frames) / path_length(r.frames), radar_frames, truth_deg,
                static_cast<unsigned long long>(r.counters.switches), r.all_finite ? 1 : 0,
                r.max_map_memory_bytes / 1e6);
  }
  return 0;
}
