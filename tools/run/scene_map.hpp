#pragma once
// The labelled point map drawn in scene.png (scene_points.pcd: x y z label, label 0 static LiDAR,
// 1 dynamic LiDAR, 2 smoke return, 3 radar). Built by the evaluator beside the fusion library: the
// points are placed with the exact sensor pose at each point's own time and carry the simulator's
// labels, so the image shows the world as the sensors saw it. One point per voxel and label,
// bounded in count, so a long run keeps a bounded file.
#include <cstdint>
#include <filesystem>
#include <unordered_set>
#include <vector>

#include <Eigen/Geometry>

#include "sensors/labels.hpp"
#include "sensors/measurements.hpp"
#include "sim/trajectory.hpp"

namespace afrlio::tools {

struct SceneMapConfig {
  double voxel = 0.25;                 // m
  std::size_t max_points = 400000;     // beyond this, new points are ignored
  int lidar_every = 5;                 // every Nth LiDAR scan enters the map
  int point_stride = 3;                // every Nth point of such a scan
  int radar_every = 5;                 // every Nth radar frame (a few hundred points each)
};

class SceneMap {
 public:
  SceneMap(const sim::Trajectory& trajectory, const Eigen::Isometry3d& T_body_lidar,
           const Eigen::Isometry3d& T_body_radar, SceneMapConfig config = {});

  void add_lidar(const sensors::LidarScan& scan, const sensors::LidarScanTruth& truth);
  void add_radar(const sensors::RadarScan& scan);
  std::size_t size() const { return points_.size(); }
  // Writes scene_points.pcd (binary PCD).
  void write(const std::filesystem::path& file) const;

 private:
  void insert(const Eigen::Vector3d& p_world, std::uint8_t label);

  struct Point {
    float x, y, z;
    std::uint8_t label;
  };
  const sim::Trajectory& trajectory_;
  Eigen::Isometry3d T_body_lidar_, T_body_radar_;
  SceneMapConfig config_;
  int lidar_scans_ = 0;
  int radar_frames_ = 0;
  std::unordered_set<std::uint64_t> occupied_;
  std::vector<Point> points_;
};

}  // namespace afrlio::tools
