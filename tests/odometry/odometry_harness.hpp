#pragma once
// Drives fusion::Odometry with the real simulator (sim::World, sim::Trajectory, sim::Bridge) and
// keeps the truth beside every estimate, for the odometry tests and benchmarks. One pass of the
// simulator feeds several methods at once, so a scene is ray-cast only once per test program.
// Truth is used here to CHECK results only; the odometry never sees it.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "fusion/odometry.hpp"
#include "sensors/config.hpp"
#include "sim/bridge.hpp"
#include "sim/config.hpp"

namespace afrlio::odometry_test {

struct Scene {
  std::string name;
  sim::WorldConfig world;
  sim::TrajectoryConfig trajectory;
  sensors::SensorsConfig sensors;
  std::uint64_t seed = 1;
  double duration = 30.0;  // s of simulated time
};

// One estimate at a LiDAR scan end with the truth at the same instant.
struct Frame {
  double t = 0.0;
  Eigen::Isometry3d T_est = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_true = Eigen::Isometry3d::Identity();
  fusion::Mode mode = fusion::Mode::kLidar;
  bool truth_degraded = false;  // the simulator's degradation truth of this scan
  bool truth_smoke = false;
  bool truth_geometry = false;
  double truth_min_eigenvalue = 0.0;
  fusion::LidarFrameReport report;  // without the per-point mask
  bool finite = true;
  std::size_t map_bytes = 0;  // both maps after this scan
};

struct MethodResult {
  fusion::Method method = fusion::Method::kAfrlio;
  std::vector<Frame> frames;
  fusion::OdometryCounters counters;
  std::size_t radar_frames_with_update = 0;
  std::size_t map_memory_bytes = 0;
  std::size_t max_map_memory_bytes = 0;
  bool all_finite = true;
};

// A hook may change an event before the odometry sees it, or drop it (return false); it runs
// once per event and the same (possibly modified) event goes to every method.
using EventHook = std::function<bool(sim::SensorEvent& event)>;

struct RunOptions {
  std::vector<fusion::Method> methods{fusion::Method::kAfrlio};
  fusion::OdometryConfig config;  // method is overwritten per run
  EventHook hook;
  int world_threads = 2;
  bool verbose = false;            // one line per LiDAR frame on stderr
};

std::vector<MethodResult> run_scene(const Scene& scene, const RunOptions& options);

// APE (RMSE of position errors) after a positions-only SE(3) Umeyama alignment (evo's -a).
double ape_rmse(const std::vector<Frame>& frames);
// The end position error after aligning the first poses, and the path length of the truth.
double end_drift(const std::vector<Frame>& frames);
double path_length(const std::vector<Frame>& frames);

const char* method_name(fusion::Method method);

// Scenes of the gates (GPS off); `duration` may be shortened by the caller.
Scene clear_scene();     // static street loop past buildings and poles
Scene smoke_scene();     // the paper's smoke experiment: a dense smoke field between buildings
Scene tunnel_scene();    // a long plain (featureless) tunnel between open stretches
Scene highway_scene();   // 1 km straight road with sparse roadside boxes, 15 m/s (memory)
Scene far_wall_scene();  // a street whose only surface facing along it is a wall 50-80 m ahead

}  // namespace afrlio::odometry_test
