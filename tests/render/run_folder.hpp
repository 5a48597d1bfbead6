#pragma once
// Synthetic run folders in the format of ../shared/spec/outputs.md, written by the tests and the
// benchmark (the real `afrlio run` is not needed to test the images).
#include <filesystem>
#include <string>
#include <vector>

#include "tests/temp_dir.hpp"
#include "tools/io/tum.hpp"
#include "tools/render/run_data.hpp"

namespace afrlio::tests {

struct SyntheticRun {
  int frames = 1000;          // 10 Hz: x from -80 to 120 m
  double speed = 2.0;         // m/s along +x, starting at x = -80
  double lateral_offset = 0.3;  // estimate offset from the ground truth, m (+y)
  double radar_from = 0.4, radar_to = 0.6;  // fraction of frames in radar mode
  double degraded_from = 0.38, degraded_to = 0.58;
  bool diverge = false;       // the estimate leaves the ground (+y) over the last 30 % of frames
  bool scene_points = true;
  int points_per_frame = 40;  // scene_points.pcd size
  std::string gps_policy = "adaptive";
  bool straight = false;      // the ground truth runs along y = 0 (no sine): positions on a line
  // The estimate pushed +y by up to this much (m) around frame 0.8 n (a bump 10 frames wide):
  // where its error is largest.
  double error_bump = 0.0;
  // The estimate written in a frame turned by est_yaw_deg about z and shifted by est_shift (m)
  // from the world's: what the SE(3) alignment of the APE undoes.
  double est_yaw_deg = 0.0;
  Eigen::Vector2d est_shift{0.0, 0.0};
};

struct SyntheticTruth {
  tools::Trajectory groundtruth, estimate;  // estimate as written in estimate.tum
  std::vector<tools::OdometryMode> modes;
  int first_radar = 0, first_lidar_again = 0;  // frame indices of the two switches
  Eigen::Vector3d dynamic_cluster{0, 0, 0};    // where the dynamic (label 1) points are
  Eigen::Vector3d radar_cluster{0, 0, 0};      // where a cluster of radar points is
};

// The render tests' folders and file writer (tests/temp_dir.hpp).
using test_support::TempDir;
using test_support::write_file;

// The scenario copied into every synthetic folder: ground 400 x 120 m, boxes, a pole, a tunnel,
// smoke and an actor.
extern const char* const kSyntheticScenario;

SyntheticTruth write_run_folder(const std::filesystem::path& dir, const SyntheticRun& run = {});

// A run folder for a scenario file: the ground truth walks its waypoints at its speed (10 Hz),
// the estimate is 0.3 m to the left, radar mode in the middle fifth; no GNSS, no point cloud.
SyntheticTruth write_run_folder_for_scenario(const std::filesystem::path& dir,
                                             const std::filesystem::path& scenario);

}  // namespace afrlio::tests
