#pragma once
// Everything the images of a run folder are drawn from (../shared/spec/outputs.md), read and
// checked: a missing or malformed file is a RenderInputError naming it.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tools/io/tum.hpp"
#include "tools/render/render_error.hpp"
#include "tools/scenario/scenario.hpp"

namespace afrlio::tools {

enum class OdometryMode : std::uint8_t { kLidar, kRadar };
enum class GpsClass : std::uint8_t { kNormal, kUncertain, kAbnormal, kNone };

// One row of timeline.csv (one LiDAR/radar frame). NaN where a figure does not apply.
struct TimelineRow {
  double t = 0.0;
  OdometryMode mode = OdometryMode::kLidar;
  bool gt_lidar_degraded = false;
  double position_error = 0.0;
  double gps_lambda = 0.0;  // chi-square test statistic of the frame's fix
  double gps_weight = 0.0;
  GpsClass gps_class = GpsClass::kNone;
};

// One GNSS fix of gps.csv, in the world frame.
struct GpsFixRecord {
  double t = 0.0;
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  GpsClass gps_class = GpsClass::kNone;
  double weight = 0.0;
  double lambda = 0.0;
  bool outlier_gt = false;
  // Rejected by the policy: classed abnormal or fused with zero weight.
  bool rejected() const {
    return gps_class == GpsClass::kAbnormal || (gps_class != GpsClass::kNone && !(weight > 0.0));
  }
};

// scene_points.pcd labels.
enum class ScenePointLabel : std::uint8_t { kLidarStatic = 0, kLidarDynamic = 1, kLidarSmoke = 2,
                                            kRadar = 3 };

struct ScenePoint {
  Eigen::Vector3f p_world = Eigen::Vector3f::Zero();
  ScenePointLabel label = ScenePointLabel::kLidarStatic;
};

// The figures of metrics.json that the images show.
struct RunSummary {
  std::string scenario, method, gps_policy;
  std::optional<long long> seed;
  std::optional<double> ape_rmse_m, duration_s, distance_m;
  std::optional<long long> frames;
  bool failed = false;
  // The adaptive GPS classes' chi-square thresholds (optional "gps_thresholds" in metrics.json);
  // defaults are the paper's T_min / T_max.
  double t_min = 12.59, t_max = 22.46;
};

struct RunData {
  std::filesystem::path dir;
  Scenario scenario;
  // The estimate and the odometry as drawn: each moved onto the ground truth by the APE's own
  // alignment (outputs.md: positions-only SE(3) Umeyama, as `evo_ape tum GT EST -a`), or as
  // written when that alignment is not possible (the flags say which).
  Trajectory groundtruth, estimate, odometry;  // odometry may be empty (file absent)
  bool estimate_aligned = false, odometry_aligned = false;
  std::vector<OdometryMode> estimate_modes;    // one per estimate pose, from the timeline
  std::vector<TimelineRow> timeline;           // sorted by t
  std::vector<GpsFixRecord> gps;               // empty when gps.csv is absent
  std::optional<std::vector<ScenePoint>> scene_points;  // absent without scene_points.pcd
  RunSummary summary;
};

// Reads a run folder. Required: scenario.yaml, groundtruth.tum, estimate.tum, timeline.csv,
// metrics.json. Optional: odometry.tum, gps.csv, scene_points.pcd. Throws RenderInputError.
RunData load_run(const std::filesystem::path& rundir);

// `est` moved by the APE's alignment onto `ref` (association within evo's 0.01 s, positions-only
// SE(3) Umeyama of the associated poses, applied to every pose of `est`). Returns false and leaves
// `est` as it is when fewer than 3 poses associate or their positions cannot fix a rotation
// (all on one line).
bool align_to_reference(const Trajectory& ref, Trajectory& est);

// Readers of the single files (exposed for tests and for other commands).
std::vector<TimelineRow> read_timeline(const std::filesystem::path& file);
std::vector<GpsFixRecord> read_gps_csv(const std::filesystem::path& file);
RunSummary read_run_summary(const std::filesystem::path& metrics_json);
std::vector<ScenePoint> read_scene_points(const std::filesystem::path& pcd);

// The mode at time t: the mode of the last timeline row at or before t (the first row's before
// it). Rows must be sorted by t and non-empty.
OdometryMode mode_at(const std::vector<TimelineRow>& timeline, double t);

}  // namespace afrlio::tools
