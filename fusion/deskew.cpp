#include "fusion/deskew.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace afrlio::fusion {
namespace {

bool finite(const sensors::LidarPoint& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.time);
}

void check_extrinsic(const Eigen::Isometry3d& T, const char* name) {
  if (!T.matrix().allFinite()) throw std::invalid_argument(std::string(name) + " is not finite");
}

// What both PoseTrajectory overloads check before touching a point.
void check_trajectory_arguments(const PoseTrajectory& traj, const Eigen::Isometry3d& T_body_lidar) {
  check_extrinsic(T_body_lidar, "deskew_scan: T_body_lidar");
  if (traj.empty()) throw std::invalid_argument("deskew_scan: the trajectory is empty");
}

// Node spacing of the interpolated map (each node from PoseTrajectory's exact pose). Linear
// interpolation errs by at most h^2/8 max|y''| with y'' ~ omega^2 range + |acceleration|: 4e-8 m
// at h = 50 us, 1 rad/s and 100 m, below a float's resolution there (7.6e-6 m); 2000 exact maps
// per 0.1 s scan instead of one per point.
// Sweeps longer than (kMaxNodes - 1) h (3.3 s) get proportionally wider spacing.
constexpr double kNodeStep = 50e-6;
constexpr std::size_t kMaxNodes = 65536;

// Both PoseTrajectory overloads: the points' x, y, z in place (stamps relative to t_start).
void deskew_in_place(std::span<sensors::LidarPoint> points, double t_start, double t_end,
                     const PoseTrajectory& traj, const Eigen::Isometry3d& T_body_lidar) {
  if (points.empty()) return;

  // Range check once: the earliest and latest point times must be inside the trajectory.
  float tmin = std::numeric_limits<float>::infinity(), tmax = -tmin;
  for (const auto& p : points) {
    if (!finite(p)) continue;
    tmin = std::min(tmin, p.time);
    tmax = std::max(tmax, p.time);
  }
  const std::size_t k_end = traj.interval(t_end);
  if (!(tmin <= tmax)) return;  // nothing finite
  const std::size_t k_first = traj.interval(t_start + tmin);
  const std::size_t k_last = traj.interval(t_start + tmax);

  const Eigen::Isometry3d T_lidar_end_world = (traj.T_world_body(t_end, k_end) * T_body_lidar).inverse();

  // The exact map (LiDAR frame at the point's time -> at the scan end) at nodes
  // kNodeStep apart from the first point's time, the intervals walked with a cursor; each point
  // interpolates linearly between the two nodes around its time.
  const auto& poses = traj.poses();
  const double t_first = t_start + static_cast<double>(tmin);
  const double span = static_cast<double>(tmax) - static_cast<double>(tmin);
  const double step = std::max(kNodeStep, span / double(kMaxNodes - 1));
  const std::size_t n_nodes = std::max<std::size_t>(2, static_cast<std::size_t>(std::ceil(span / step)) + 1);
  std::vector<Eigen::Isometry3d> nodes(n_nodes);
  std::size_t k = k_first;
  for (std::size_t j = 0; j < n_nodes; ++j) {
    const double t = t_first + static_cast<double>(j) * step;
    while (k < k_last && t >= poses[k + 1].t) ++k;
    nodes[j] = T_lidar_end_world * traj.T_world_body(t, k) * T_body_lidar;
  }
  const double inv_step = 1.0 / step;
  for (sensors::LidarPoint& p : points) {
    if (!finite(p)) continue;
    const double s = (static_cast<double>(p.time) - static_cast<double>(tmin)) * inv_step;
    const std::size_t j = std::min(static_cast<std::size_t>(s), n_nodes - 2);
    const double alpha = s - static_cast<double>(j);
    const Eigen::Vector3d x(p.x, p.y, p.z);
    const Eigen::Vector3d y0 = nodes[j] * x;
    const Eigen::Vector3d y = y0 + alpha * (nodes[j + 1] * x - y0);
    p.x = static_cast<float>(y.x());
    p.y = static_cast<float>(y.y());
    p.z = static_cast<float>(y.z());
  }
}

}  // namespace

void deskew_scan(const sensors::LidarScan& scan, const PoseTrajectory& traj,
                 const Eigen::Isometry3d& T_body_lidar, std::vector<sensors::LidarPoint>& out) {
  check_trajectory_arguments(traj, T_body_lidar);
  out.assign(scan.points.begin(), scan.points.end());
  deskew_in_place(out, scan.t_start, scan.t_end, traj, T_body_lidar);
}

void deskew_scan(sensors::LidarScan& scan, const PoseTrajectory& traj, const Eigen::Isometry3d& T_body_lidar) {
  check_trajectory_arguments(traj, T_body_lidar);
  deskew_in_place(scan.points, scan.t_start, scan.t_end, traj, T_body_lidar);
}

void deskew_scan(const sensors::LidarScan& scan, const PoseAtTime& T_world_body,
                 const Eigen::Isometry3d& T_body_lidar, std::vector<sensors::LidarPoint>& out) {
  check_extrinsic(T_body_lidar, "deskew_scan: T_body_lidar");
  if (!T_world_body) throw std::invalid_argument("deskew_scan: no pose function");
  out.assign(scan.points.begin(), scan.points.end());
  const Eigen::Isometry3d T_end_inv = (T_world_body(scan.t_end) * T_body_lidar).inverse();
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const sensors::LidarPoint& p = scan.points[i];
    if (!finite(p)) continue;
    const Eigen::Isometry3d T =
        T_end_inv * T_world_body(scan.t_start + static_cast<double>(p.time)) * T_body_lidar;
    const Eigen::Vector3d y = T * Eigen::Vector3d(p.x, p.y, p.z);
    out[i].x = static_cast<float>(y.x());
    out[i].y = static_cast<float>(y.y());
    out[i].z = static_cast<float>(y.z());
  }
}

Eigen::Isometry3d T_lidar_radar(const PoseAtTime& T_world_body, double t_radar, double t_lidar,
                                const Eigen::Isometry3d& T_body_radar,
                                const Eigen::Isometry3d& T_body_lidar) {
  check_extrinsic(T_body_radar, "T_lidar_radar: T_body_radar");
  check_extrinsic(T_body_lidar, "T_lidar_radar: T_body_lidar");
  if (!T_world_body) throw std::invalid_argument("T_lidar_radar: no pose function");
  // Radar frame at t_radar -> world -> LiDAR frame at t_lidar.
  return (T_world_body(t_lidar) * T_body_lidar).inverse() * T_world_body(t_radar) * T_body_radar;
}

std::vector<DynamicRadarPoint> align_radar_points(const sensors::RadarScan& radar,
                                                  std::span<const int> indices,
                                                  std::span<const int> cluster,
                                                  std::span<const double> radial_speed,
                                                  const Eigen::Isometry3d& T_lr, double dt_radial) {
  check_extrinsic(T_lr, "align_radar_points: T_lidar_radar");
  const std::size_t n = radar.points.size();
  if (cluster.size() != n || radial_speed.size() != n) {
    std::ostringstream os;
    os << "align_radar_points: cluster (" << cluster.size() << ") and radial_speed ("
       << radial_speed.size() << ") must have one value per radar point (" << n << ")";
    throw std::invalid_argument(os.str());
  }
  std::vector<DynamicRadarPoint> out;
  out.reserve(indices.size());
  for (int i : indices) {
    if (i < 0 || static_cast<std::size_t>(i) >= n) {
      throw std::invalid_argument("align_radar_points: index " + std::to_string(i) +
                                  " is outside the radar scan");
    }
    const sensors::RadarPoint& rp = radar.points[i];
    Eigen::Vector3d x(rp.x, rp.y, rp.z);
    const double r = x.norm();
    if (!x.allFinite() || !(r > 0.0)) continue;
    const double s = radial_speed[i];
    if (dt_radial != 0.0 && std::isfinite(s)) x += (s * dt_radial / r) * x;
    DynamicRadarPoint d;
    d.p_lidar = T_lr * x;
    d.cluster = cluster[i];
    d.radial_speed = std::isfinite(s) ? s : 0.0;
    out.push_back(d);
  }
  return out;
}

}  // namespace afrlio::fusion
