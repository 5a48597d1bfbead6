#pragma once
// Radar-assisted removal of dynamic LiDAR points (paper III-B, equation 2):
//   L_filtered = { L_i in L : min_j d(L_i, R^D_j) > epsilon }
// with a kd-tree over the radar dynamic points R^D (already in the LiDAR frame at the scan end).
// Radar is sparse (two or three detections on a pedestrian), so each radar cluster's extent is
// used as well: a vertical column (body axes) around the cluster, grown by a margin and by how far
// the target can move in one sweep, from the local ground up to the object's height. Removed points
// close to the local ground (median height of the ground around the column) are restored.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "fusion/deskew.hpp"
#include "fusion/imu_integrator.hpp"
#include "fusion/preprocess_config.hpp"
#include "fusion/radar_segmentation.hpp"
#include "sensors/measurements.hpp"

namespace afrlio::fusion {

struct DynamicRemovalResult {
  std::vector<std::uint8_t> removed;  // per LiDAR point: 1 when dynamic (removed)
  std::size_t n_removed = 0;
  std::size_t n_ground_restored = 0;  // would have been removed, kept as ground
  std::size_t n_clusters = 0;         // radar clusters whose extent was used
};

// points: LiDAR points in the LiDAR frame at the scan end (deskewed); radar: dynamic radar points
// in the same frame. T_body_lidar gives the vertical and the ground. Non-finite points are kept.
// Throws std::invalid_argument on a bad config or extrinsic.
DynamicRemovalResult remove_dynamic_points(std::span<const sensors::LidarPoint> points,
                                           std::span<const DynamicRadarPoint> radar,
                                           const Eigen::Isometry3d& T_body_lidar,
                                           const DynamicRemovalConfig& config);

// The motion of one radar cluster (a track of fusion/radar_tracks.hpp), indexed by
// DynamicRadarPoint::cluster: its velocity in LiDAR axes and the radius its position uncertainty
// adds to the column.
struct ClusterMotion {
  Eigen::Vector3d v_lidar = Eigen::Vector3d::Zero();
  double extra_radius = 0.0;  // m
};

// The same where the clusters move: a LiDAR point fired at point.time (s after the scan start;
// the scan lasts scan_span s) meets cluster k's column where it was then, its centre moved by
// motion[k].v_lidar * (point.time - scan_span) from the scan-end position (deskewing removes the
// ego motion, not the target's). Clusters without an entry in motion (or with a negative id) do
// not move.
DynamicRemovalResult remove_dynamic_points(std::span<const sensors::LidarPoint> points,
                                           std::span<const DynamicRadarPoint> radar,
                                           std::span<const ClusterMotion> motion, double scan_span,
                                           const Eigen::Isometry3d& T_body_lidar,
                                           const DynamicRemovalConfig& config);

// The points not removed, in their order.
void keep_static_points(std::span<const sensors::LidarPoint> points,
                        const DynamicRemovalResult& result, std::vector<sensors::LidarPoint>& out);
// The same in place: `points` keeps the points not removed, in their order.
void keep_static_points(std::vector<sensors::LidarPoint>& points, const DynamicRemovalResult& result);

void validate(const DynamicRemovalConfig& config);

// The LiDAR step of III-B for one scan, with reusable buffers: deskew to the scan end, place the
// radar frame's dynamic points in that frame (IMU poses at both stamps, radial motion), remove
// (equation 2). Without a radar frame (radar == nullptr or not segmented) nothing is removed.
struct LidarPreprocessResult {
  std::vector<sensors::LidarPoint> deskewed;  // every input point, LiDAR frame at scan.t_end
  std::vector<DynamicRadarPoint> radar_dynamic;  // radar dynamic points in the same frame
  std::vector<ClusterMotion> motion;             // per cluster, when tracks were used
  DynamicRemovalResult removal;                  // per input point
  std::vector<sensors::LidarPoint> filtered;     // L_filtered: deskewed points not removed
};

void preprocess_lidar(const sensors::LidarScan& scan, const PoseTrajectory& trajectory,
                      const sensors::RadarScan* radar, const RadarFrame* radar_frame,
                      const Eigen::Isometry3d& T_body_lidar, const Eigen::Isometry3d& T_body_radar,
                      const DynamicRemovalConfig& config, LidarPreprocessResult& out);

// One radar frame for the overload below.
struct RadarFrameInput {
  const sensors::RadarScan* scan = nullptr;
  const RadarFrame* frame = nullptr;
};

// The same with several radar frames (e.g. the two latest): the dynamic points of every
// segmented frame are placed in the scan-end frame (each by its own stamp) and used together,
// their clusters kept apart. A 4D radar sees a pedestrian in only some frames (two or three
// detections when it does), so the frames before the latest one fill its gaps: on crowd.yaml the
// three latest frames lift the share of the moving-actor points in the radar's view removed from
// 0.88 (one frame) to 0.93 (tests/preprocess_world). The trajectory must cover the oldest stamp.
void preprocess_lidar(const sensors::LidarScan& scan, const PoseTrajectory& trajectory,
                      std::span<const RadarFrameInput> radar,
                      const Eigen::Isometry3d& T_body_lidar, const Eigen::Isometry3d& T_body_radar,
                      const DynamicRemovalConfig& config, LidarPreprocessResult& out);

class RadarTracker;

// The same with the radar tracks (fusion/radar_tracks.hpp) instead of frames: every live track,
// predicted to the scan end with its velocity, with the extent of its recent detections, meets
// each LiDAR point at the point's own time. trajectory gives T_world_body in the tracker's fixed
// frame. out.radar_dynamic holds the tracks' extent points (cluster = track index).
void preprocess_lidar(const sensors::LidarScan& scan, const PoseTrajectory& trajectory,
                      const RadarTracker& tracks, const Eigen::Isometry3d& T_body_lidar,
                      const DynamicRemovalConfig& config, LidarPreprocessResult& out);

}  // namespace afrlio::fusion
