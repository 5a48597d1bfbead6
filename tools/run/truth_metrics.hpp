#pragma once
// The evaluator beside the fusion library: compares what the front end and back end did with
// the simulator's labels and truth. Truth flows only into this file's inputs, never into fusion/.
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "fusion/odometry.hpp"
#include "sensors/config.hpp"
#include "sensors/labels.hpp"
#include "sensors/measurements.hpp"
#include "sensors/truth.hpp"

namespace afrlio::tools {

struct RadarFrameScore {
  int n_static = 0, n_dynamic = 0, n_noise = 0;
  std::optional<double> ego_velocity_error;  // |v_est - v_true| in the radar frame, m/s
};

struct LidarFrameScore {
  int n_points = 0, n_removed = 0;
};

class TruthMetrics {
 public:
  TruthMetrics(const sensors::SensorsConfig& sensors, const Eigen::Isometry3d& T_body_lidar,
               const Eigen::Isometry3d& T_body_radar);

  // body: the exact body state at the radar frame's stamp.
  RadarFrameScore add_radar(const sensors::RadarScan& scan, const sensors::RadarScanTruth& truth,
                            const fusion::RadarFrameReport& report, const sensors::BodyState& body);
  LidarFrameScore add_lidar(const sensors::LidarScan& scan, const sensors::LidarScanTruth& truth,
                            const fusion::LidarFrameReport& report);

  std::optional<double> ego_velocity_rmse() const;
  std::optional<double> dynamic_precision() const;
  std::optional<double> dynamic_recall() const;
  std::optional<double> lidar_dynamic_removed_recall() const;
  std::optional<double> lidar_static_removed_rate() const;

 private:
  bool in_radar_fov(const sensors::LidarPoint& p) const;

  sensors::SensorsConfig sensors_;
  Eigen::Isometry3d T_radar_lidar_;
  Eigen::Matrix3d R_body_radar_;
  Eigen::Vector3d p_body_radar_;
  double ego_sq_sum_ = 0.0;
  std::uint64_t ego_count_ = 0;
  std::uint64_t dyn_tp_ = 0, dyn_fp_ = 0, dyn_fn_ = 0;
  std::uint64_t lidar_dyn_in_fov_ = 0, lidar_dyn_removed_ = 0;
  std::uint64_t lidar_static_ = 0, lidar_static_removed_ = 0;
};

}  // namespace afrlio::tools
