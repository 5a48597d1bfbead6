// LiDAR scans in the odometry front end (paper III-B and III-C): gate, deskew, radar-assisted
// dynamic removal (equation 2), features and the degradation test, downsampling, the iterated
// point-to-plane update (equation 4) and the map insertion.
#include <algorithm>
#include <cmath>
#include <exception>

#include "fusion/degeneracy_evidence.hpp"
#include "fusion/odometry_impl.hpp"

namespace afrlio::fusion {
namespace {

// Below this many map points a scan is inserted without an update (the first scan).
constexpr std::size_t kMinMapPoints = 100;

bool finite_point(const sensors::LidarPoint& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.time);
}

}  // namespace

std::optional<FrameEstimate> Odometry::Impl::add_lidar(const sensors::LidarScan& scan,
                                                       LidarFrameReport& report) {
  report = LidarFrameReport{};
  report.t = scan.t_end;
  report.points_in = scan.points.size();
  report.removed.assign(scan.points.size(), 0);
  if (!accept_stamp(scan.t_end, last_lidar_t)) {
    ++counters.lidar_rejected;
    return std::nullopt;
  }
  if (!filter) return std::nullopt;
  if (scan.points.empty()) ++counters.lidar_empty;
  const double t = std::max(scan.t_end, t_filter);
  propagate_to(t);
  if (uses_lidar()) {
    try {
      process_lidar(scan, report);
    } catch (const std::exception&) {
      ++counters.lidar_errors;  // the scan is skipped; the filter keeps its state
    }
    guard_filter();
  }
  return estimate(t);
}

std::size_t Odometry::Impl::gate_lidar_points(const sensors::LidarScan& scan, LidarFrameReport& report) {
  const LidarInputConfig& in = config.lidar_input;
  double t_start = scan.t_start;
  if (!std::isfinite(t_start) || t_start > scan.t_end) t_start = scan.t_end;
  const double span = scan.t_end - t_start;
  gated.t_start = t_start;
  gated.t_end = scan.t_end;
  // Sized for every point, written by position, trimmed after (no growth test per point).
  gated.points.resize(scan.points.size());
  gated_index.resize(scan.points.size());
  const double min2 = in.min_range * in.min_range, max2 = in.max_range * in.max_range;
  const double near2 = config.degradation.near_range * config.degradation.near_range;
  std::size_t dropped = 0, near = 0, n = 0;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const sensors::LidarPoint& p = scan.points[i];
    if (!finite_point(p)) {
      ++counters.nan_points;
      ++dropped;
      continue;
    }
    const double r2 = double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z;
    if (r2 < min2 || r2 > max2 || p.time < -in.time_slack || p.time > span + in.time_slack) {
      ++dropped;
      continue;
    }
    gated.points[n] = p;
    gated_index[n] = static_cast<int>(i);
    ++n;
    near += r2 < near2 ? 1 : 0;
  }
  gated.points.resize(n);
  gated_index.resize(n);
  report.points_dropped = dropped;
  report.near_ratio = gated.points.empty() ? 0.0 : double(near) / double(gated.points.size());
  return gated.points.size();
}

void Odometry::Impl::remove_dynamic(const PoseTrajectory* trajectory, double t_end, LidarFrameReport& report) {
  const DynamicRadar& dr = dynamic_radar;
  const bool usable = uses_radar() && trajectory != nullptr && !radar_tracker.tracks().empty() &&
                      t_end - dr.t <= config.lidar_input.max_radar_age && dr.t <= t_end + 0.05;
  if (!usable) return;
  // The radar tracks at the scan end, each met at a point's own time (fusion/radar_tracks.hpp).
  std::vector<DynamicRadarPoint> aligned;
  std::vector<ClusterMotion> motion;
  radar_tracker.objects_at(t_end, trajectory->T_world_body(t_end) * extrinsics.T_body_lidar, aligned, motion);
  const DynamicRemovalResult result = remove_dynamic_points(gated.points, aligned, motion, gated.t_end - gated.t_start,
                                                            extrinsics.T_body_lidar, config.dynamic_removal);
  for (std::size_t j = 0; j < result.removed.size() && j < gated_index.size(); ++j) {
    if (result.removed[j] != 0) report.removed[static_cast<std::size_t>(gated_index[j])] = 1;
  }
  report.points_removed = result.n_removed;
  keep_static_points(gated.points, result);
}

void Odometry::Impl::insert_lidar(const NavState& x) {
  const Eigen::Matrix3d R_world_lidar = x.R_world_body * extrinsics.T_body_lidar.linear();
  const Eigen::Vector3d p_world_lidar = x.R_world_body * extrinsics.T_body_lidar.translation() + x.p_world_body;
  // With LidarInputConfig::map_first_wins the map keeps the first point of each leaf
  // (VoxelMapConfig::keep_first, set by the constructor).
  world_points.resize(scan_ds.size());
  for (std::size_t i = 0; i < scan_ds.size(); ++i) world_points[i] = R_world_lidar * scan_ds[i] + p_world_lidar;
  lidar_map.insert(world_points);
  lidar_map.update_region(x.p_world_body);
}

void Odometry::Impl::process_lidar(const sensors::LidarScan& scan, LidarFrameReport& report) {
  std::size_t n_gated = gate_lidar_points(scan, report);
  // Snowflake returns out before anything else sees the scan (fusion/lidar_precipitation_filter.hpp);
  // gated_index is compacted with the points. The near ratio above still counts them.
  if (config.precipitation.enabled) {
    report.points_precipitation = precipitation_filter.apply(gated.points, &gated_index);
    n_gated = gated.points.size();
  }

  // Deskew to the scan end with the IMU; the trajectory also covers the latest radar frame.
  double t_from = gated.t_start;
  if (dynamic_radar.valid) t_from = std::min(t_from, std::max(dynamic_radar.t, gated.t_end - 1.0));
  PoseTrajectory trajectory;
  const bool have_trajectory = n_gated > 0 && config.lidar_input.deskew && history.trajectory(t_from, gated.t_end, 0.2, trajectory);
  // The scan is worked on in place from here (deskewed, then the static points kept): one copy
  // of it per frame, not four.
  if (have_trajectory) deskew_scan(gated, trajectory, extrinsics.T_body_lidar);

  remove_dynamic(have_trajectory ? &trajectory : nullptr, gated.t_end, report);
  const std::span<const sensors::LidarPoint> kept = gated.points;

  extract_features(kept, config.features, features, feature_scratch);
  report.feature_ratio = features.feature_ratio();

  if (config.lidar_input.keep_measured_points) {
    point_downsampler.apply(kept, scan_ds);
  } else {
    downsampler.apply(kept, scan_ds);
  }
  report.points_used = scan_ds.size();

  // The iterated update on a copy: committed under the policy, the "shadow" otherwise.
  const bool map_ready = lidar_map.size() >= kMinMapPoints;
  DegradationEvidence evidence;
  evidence.points = scan_ds.size();
  evidence.near_ratio = report.near_ratio;
  evidence.feature_ratio = report.feature_ratio;
  evidence.match_ratio = 1.0;  // nothing to test against yet: healthy
  evidence.min_normalized_eigenvalue = 1.0;
  std::optional<Ieskf> trial;
  DegenerateDirections lidar_degenerate;
  const bool afrlio = config.method == Method::kAfrlio;
  // In radar mode the trial is the LiDAR update restricted to its well-conditioned subspace.
  const bool subspace_trial = afrlio && mode == Mode::kRadar && config.radar_mode_lidar_subspace;
  if (map_ready && !scan_ds.empty()) {
    lidar_model.set_scan(scan_ds, extrinsics.T_body_lidar);
    trial.emplace(*filter);
    if (subspace_trial) {
      WellConditionedModel well_conditioned(lidar_model, config.lidar_subspace_min_eigenvalue);
      trial->update(well_conditioned);
      lidar_degenerate = well_conditioned.degenerate();
      report.degenerate_directions = lidar_degenerate.count;
    } else {
      trial->update(lidar_model);
    }
    report.matched = lidar_model.matched();
    report.match_ratio = double(report.matched) / double(scan_ds.size());
    if (config.degeneracy_from_scan) {
      scan_map.clear();
      scan_map.insert(scan_ds);
      // Fitted within the scan (far walls to a wider neighbourhood), each normal weighted by the
      // raw returns of its voxel as the truth counts them; healthy if that or the unweighted
      // five-neighbour scatter says so (fusion/degeneracy_evidence.hpp).
      DegeneracyScatterConfig degeneracy;
      degeneracy.scan_fit = config.point_to_plane;
      degeneracy.scan_fit.neighbours = config.degeneracy_neighbours;
      degeneracy.min_planarity = config.degeneracy_min_planarity;
      degeneracy.far_range = config.degeneracy_far_range;
      degeneracy.wide_neighbours = config.degeneracy_wide_neighbours;
      degeneracy.wide_angle = config.degeneracy_wide_angle;
      degeneracy.use_map = config.degeneracy_map_assist;
      degeneracy.map_fit = config.point_to_plane;
      degeneracy.stride = config.degeneracy_stride;
      degeneracy.max_weight = config.degeneracy_max_returns;
      const NavState& x = trial->state();
      Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
      T_world_body.linear() = x.R_world_body;
      T_world_body.translation() = x.p_world_body;
      // The raw returns of each scan voxel, as the downsampler counted them.
      degeneracy_returns.clear();
      if (config.degeneracy_weight_by_returns) {
        for (std::size_t i = 0; i < scan_ds.size(); ++i) {
          const std::size_t n = config.lidar_input.keep_measured_points ? point_downsampler.count_at(scan_ds[i], i)
                                                                        : downsampler.count_at(scan_ds[i], i);
          degeneracy_returns.push_back(static_cast<double>(n));
        }
      }
      // The voxels' raw returns test the fits (OdometryConfig::degeneracy_leaf_fit).
      const bool leaf_fit = config.degeneracy_leaf_fit && !config.lidar_input.keep_measured_points;
      const DegeneracyScatter d =
          degeneracy_normal_scatter(scan_map, scan_ds, degeneracy_returns, lidar_map,
                                    T_world_body * extrinsics.T_body_lidar, degeneracy,
                                    leaf_fit ? &downsampler : nullptr);
      report.min_normalized_eigenvalue = min_normalized_eigenvalue(d.scatter);
      if (config.degeneracy_keep_scan_only) {
        report.min_normalized_eigenvalue =
            std::max(report.min_normalized_eigenvalue, min_normalized_eigenvalue(d.scan_only));
      }
    } else {
      report.min_normalized_eigenvalue = min_normalized_eigenvalue(lidar_model.normal_scatter());
    }
    evidence.match_ratio = report.match_ratio;
    evidence.min_normalized_eigenvalue = report.min_normalized_eigenvalue;
  }

  // Degradation: the hysteresis state only drives afrlio; the others just report.
  const DegradationVerdict verdict =
      config.method == Method::kAfrlio ? detector.update(evidence) : detector.assess(evidence);
  report.degraded = verdict.frame_degraded;
  report.degradation_score = verdict.score;
  if (config.method == Method::kAfrlio && verdict.changed) {
    mode = verdict.degraded ? Mode::kRadar : Mode::kLidar;
    ++counters.switches;
  }

  const DegradationConfig& dc = config.degradation;
  const bool smoke_like = static_cast<int>(evidence.points) < dc.min_points ||
                          evidence.near_ratio > dc.max_near_ratio ||
                          evidence.feature_ratio < dc.min_feature_ratio ||
                          evidence.match_ratio < dc.min_match_ratio;
  frames_since_smoke_like = smoke_like ? 0 : std::min(frames_since_smoke_like + 1, 1 << 20);

  // afrlio trusts only healthy frames in LiDAR mode; lio and lrio use every scan (FAST-LIO2's
  // behaviour). In radar mode afrlio commits the well-conditioned part of the LiDAR update while
  // the degradation is geometric alone (no smoke sign in this frame or the frames_to_recover
  // before it: a LiDAR seeing backscatter stays out).
  const bool healthy_commit = lidar_updates() && (!afrlio || !verdict.frame_degraded);
  const bool subspace_commit = subspace_trial && mode == Mode::kRadar && frames_since_smoke_like > dc.frames_to_recover;
  const bool commit = trial && (healthy_commit || subspace_commit);
  if (commit) {
    *filter = *trial;
    report.update_applied = true;
  }
  if (subspace_commit && commit) {
    scene_degenerate = lidar_degenerate;
    scene_degenerate_t = gated.t_end;
  } else {
    scene_degenerate = DegenerateDirections{};
  }

  // Map: lio/lrio insert every scan at the updated pose. afrlio inserts scans that are not
  // smoke-like (enough voxels, few near returns, features and map matches; a featureless
  // geometry is fine), so the LiDAR submap follows the robot in radar mode too: in LiDAR mode at
  // the updated pose (or the shadow pose of a frame judged degraded), in radar mode at the
  // filter's radar-inertial pose. The shadow pose of a degenerate scene drifts where the LiDAR
  // cannot see: on tunnel_gnss (GPS off) it tilted the submap, the switch back to LiDAR then
  // pitched the filter by 6 mrad (2.1 -> 8.5) and the height drifted 1.3 m over the 200 m after
  // the tunnel; at the filter's pose the switch back moves the pitch by 0.5 mrad, the height
  // drifts 0.5 m and the APE is 0.66 m instead of 0.76.
  // Nor the frames_to_recover scans after a smoke-like one: the smoke's tail still returns
  // backscatter below the thresholds (demo, 38.0-38.3 s: 31-45% near returns), which, mapped,
  // pulled the LiDAR registration after the switch back along the road (+0.66 m in 3.5 s,
  // +0.24 m without them; the front end's probe).
  if (scan_ds.empty()) return;
  const bool smoke_tail = frames_since_smoke_like <= dc.frames_to_recover;  // smoke_like included
  if (!map_ready || !afrlio || !smoke_tail) {
    const bool radar_mode = afrlio && mode == Mode::kRadar;
    insert_lidar(commit || !trial || radar_mode ? filter->state() : trial->state());
  }
}

}  // namespace afrlio::fusion
