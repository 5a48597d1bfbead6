#include "fusion/dynamic_removal.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nanoflann.hpp>

#include "fusion/radar_tracks.hpp"

namespace afrlio::fusion {
namespace {

struct Cloud {
  const std::vector<Eigen::Vector3d>* pts;
  std::size_t kdtree_get_point_count() const { return pts->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return (*pts)[i][static_cast<int>(dim)];
  }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const { return false; }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud,
                                                 3, std::uint32_t>;

// Stops the search at the first radar point within the radius (equation 2 needs only one).
struct FirstHit {
  double radius2;
  std::uint32_t index = 0;
  bool found = false;
  std::size_t size() const { return found ? 1 : 0; }
  bool full() const { return true; }
  double worstDist() const { return radius2; }
  bool addPoint(double d2, std::uint32_t i) {
    if (d2 > radius2) return true;
    index = i;
    found = true;
    return false;
  }
};

// The extent of one radar cluster, body axes at the scan end.
struct Column {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // at the scan end
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // body axes
  double extra_radius = 0.0;
  double radius = 0.0;        // removal radius
  double search_radius = 0.0;  // ground search radius
  double z_top = 0.0;         // highest radar point
  double top = 0.0;           // removal top (set once the ground is known)
  double ground = 0.0;
  std::vector<float> ground_z;
};

struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  void grow(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(b);
  }
  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
};

bool finite(const sensors::LidarPoint& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

void check(bool ok, const char* name, double value) {
  if (ok) return;
  std::ostringstream os;
  os << "DynamicRemovalConfig." << name << " = " << value << " is out of range";
  throw std::invalid_argument(os.str());
}

void check_removal_mask(const DynamicRemovalResult& result, std::size_t n_points) {
  if (result.removed.size() != n_points) {
    throw std::invalid_argument("keep_static_points: the removal mask has " +
                                std::to_string(result.removed.size()) + " entries for " +
                                std::to_string(n_points) + " points");
  }
}

}  // namespace

void validate(const DynamicRemovalConfig& c) {
  check(c.epsilon >= 0.0 && std::isfinite(c.epsilon), "epsilon", c.epsilon);
  check(c.horizontal_margin >= 0.0, "horizontal_margin", c.horizontal_margin);
  check(c.speed_margin_time >= 0.0, "speed_margin_time", c.speed_margin_time);
  check(c.vertical_margin >= 0.0, "vertical_margin", c.vertical_margin);
  check(c.min_object_height >= 0.0, "min_object_height", c.min_object_height);
  check(c.ground_restore_height >= 0.0, "ground_restore_height", c.ground_restore_height);
  check(std::isfinite(c.ground_z_body), "ground_z_body", c.ground_z_body);
  check(c.ground_search_band >= 0.0, "ground_search_band", c.ground_search_band);
  check(c.ground_search_ring >= 0.0, "ground_search_ring", c.ground_search_ring);
  check(c.min_ground_points >= 1, "min_ground_points", c.min_ground_points);
}

DynamicRemovalResult remove_dynamic_points(std::span<const sensors::LidarPoint> points,
                                           std::span<const DynamicRadarPoint> radar,
                                           const Eigen::Isometry3d& T_body_lidar,
                                           const DynamicRemovalConfig& c) {
  return remove_dynamic_points(points, radar, {}, 0.0, T_body_lidar, c);
}

DynamicRemovalResult remove_dynamic_points(std::span<const sensors::LidarPoint> points,
                                           std::span<const DynamicRadarPoint> radar,
                                           std::span<const ClusterMotion> motion, double scan_span,
                                           const Eigen::Isometry3d& T_body_lidar,
                                           const DynamicRemovalConfig& c) {
  validate(c);
  if (!std::isfinite(scan_span) || scan_span < 0.0)
    throw std::invalid_argument("remove_dynamic_points: scan_span = " + std::to_string(scan_span) +
                                " s is not a duration");
  if (!T_body_lidar.matrix().allFinite())
    throw std::invalid_argument("remove_dynamic_points: T_body_lidar is not finite");
  DynamicRemovalResult out;
  out.removed.assign(points.size(), 0);

  // Radar points in body axes; clusters and their columns.
  std::vector<Eigen::Vector3d> q;
  std::vector<int> column_of;  // per radar point: its column, or -1
  std::vector<double> speed_of;
  q.reserve(radar.size());
  std::map<int, int> column_id;
  std::vector<Column> columns;
  for (const DynamicRadarPoint& r : radar) {
    if (!r.p_lidar.allFinite()) continue;
    q.push_back(T_body_lidar * r.p_lidar);
    int col = -1;
    if (c.use_cluster_extent && r.cluster >= 0) {
      auto [it, inserted] = column_id.try_emplace(r.cluster, static_cast<int>(columns.size()));
      if (inserted) {
        columns.emplace_back();
        if (static_cast<std::size_t>(r.cluster) < motion.size()) {
          const ClusterMotion& m = motion[static_cast<std::size_t>(r.cluster)];
          if (m.v_lidar.allFinite()) columns.back().velocity = (T_body_lidar.linear() * m.v_lidar).head<2>();
          if (std::isfinite(m.extra_radius)) columns.back().extra_radius = std::max(m.extra_radius, 0.0);
        }
      }
      col = it->second;
    }
    column_of.push_back(col);
    speed_of.push_back(std::isfinite(r.radial_speed) ? std::abs(r.radial_speed) : 0.0);
  }
  if (q.empty()) return out;
  out.n_clusters = columns.size();

  // Column geometry: centroid, horizontal radius, top, speed margin.
  {
    std::vector<int> count(columns.size(), 0);
    std::vector<double> speed(columns.size(), 0.0);
    for (std::size_t j = 0; j < q.size(); ++j) {
      if (column_of[j] < 0) continue;
      columns[column_of[j]].center += q[j].head<2>();
      speed[column_of[j]] += speed_of[j];
      ++count[column_of[j]];
    }
    for (std::size_t k = 0; k < columns.size(); ++k) {
      columns[k].center /= count[k];
      speed[k] /= count[k];
      columns[k].z_top = -std::numeric_limits<double>::infinity();
    }
    for (std::size_t j = 0; j < q.size(); ++j) {
      if (column_of[j] < 0) continue;
      Column& col = columns[column_of[j]];
      col.radius = std::max(col.radius, (q[j].head<2>() - col.center).norm());
      col.z_top = std::max(col.z_top, q[j].z());
    }
    for (std::size_t k = 0; k < columns.size(); ++k) {
      columns[k].radius += c.horizontal_margin + c.speed_margin_time * speed[k] + columns[k].extra_radius;
      // The ground annulus around the column at the scan end, wide enough for the sweep.
      columns[k].search_radius = columns[k].radius + c.ground_search_ring;
    }
  }

  // Where each column was when a point was fired (its centre moves by velocity * (time - scan_span)).
  auto center_at = [scan_span](const Column& col, float time) {
    return Eigen::Vector2d(col.center + col.velocity * (static_cast<double>(time) - scan_span));
  };

  // Pass 1: the local ground around every column.
  const Eigen::Matrix3d R_bl = T_body_lidar.linear();
  const Eigen::Vector3d t_bl = T_body_lidar.translation();
  Box search_box;
  for (const Column& col : columns) {
    const Eigen::Vector2d r2 = Eigen::Vector2d::Constant(col.search_radius);
    for (const Eigen::Vector2d& ctr : {col.center, Eigen::Vector2d(col.center - col.velocity * scan_span)}) {
      search_box.grow(Eigen::Vector3d((ctr - r2).x(), (ctr - r2).y(), c.ground_z_body - c.ground_search_band),
                      Eigen::Vector3d((ctr + r2).x(), (ctr + r2).y(), c.ground_z_body + c.ground_search_band));
    }
  }
  if (c.restore_ground && !columns.empty()) {
    for (const sensors::LidarPoint& lp : points) {
      if (!finite(lp)) continue;
      const Eigen::Vector3d p = R_bl * Eigen::Vector3d(lp.x, lp.y, lp.z) + t_bl;
      if (!search_box.contains(p)) continue;
      for (Column& col : columns) {
        // The annulus around the column: ground near the object, not the object's own lowest points.
        const double d2 = (p.head<2>() - center_at(col, lp.time)).squaredNorm();
        if (d2 > col.radius * col.radius && d2 <= col.search_radius * col.search_radius)
          col.ground_z.push_back(static_cast<float>(p.z()));
      }
    }
  }
  for (Column& col : columns) {
    col.ground = c.ground_z_body;
    if (static_cast<int>(col.ground_z.size()) >= c.min_ground_points) {
      auto mid = col.ground_z.begin() + col.ground_z.size() / 2;
      std::nth_element(col.ground_z.begin(), mid, col.ground_z.end());
      col.ground = *mid;
    }
    col.top = std::max(col.z_top + c.vertical_margin, col.ground + c.min_object_height);
  }

  // Pass 2: equation (2) balls and cluster columns; ground restored.
  Box remove_box;
  const Eigen::Vector3d e = Eigen::Vector3d::Constant(c.epsilon);
  for (const Eigen::Vector3d& x : q) remove_box.grow(x - e, x + e);
  for (const Column& col : columns) {
    for (const Eigen::Vector2d& ctr : {col.center, Eigen::Vector2d(col.center - col.velocity * scan_span)}) {
      remove_box.grow(Eigen::Vector3d(ctr.x() - col.radius, ctr.y() - col.radius,
                                      -std::numeric_limits<double>::infinity()),
                      Eigen::Vector3d(ctr.x() + col.radius, ctr.y() + col.radius, col.top));
    }
  }
  const Cloud cloud{&q};
  Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  const double eps2 = c.epsilon * c.epsilon;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const sensors::LidarPoint& lp = points[i];
    if (!finite(lp)) continue;
    const Eigen::Vector3d p = R_bl * Eigen::Vector3d(lp.x, lp.y, lp.z) + t_bl;
    if (!remove_box.contains(p)) continue;
    bool hit = false;
    double ground = c.ground_z_body;
    for (const Column& col : columns) {
      if (p.z() <= col.top &&
          (p.head<2>() - center_at(col, lp.time)).squaredNorm() <= col.radius * col.radius) {
        hit = true;
        ground = col.ground;
        break;
      }
    }
    if (!hit && c.epsilon > 0.0) {
      FirstHit h{eps2};
      tree.findNeighbors(h, p.data(), nanoflann::SearchParams(32, 0.f, false));
      if (h.found) {
        hit = true;
        if (column_of[h.index] >= 0) ground = columns[column_of[h.index]].ground;
      }
    }
    if (!hit) continue;
    if (c.restore_ground && p.z() < ground + c.ground_restore_height) {
      ++out.n_ground_restored;
      continue;
    }
    out.removed[i] = 1;
    ++out.n_removed;
  }
  return out;
}

void keep_static_points(std::span<const sensors::LidarPoint> points,
                        const DynamicRemovalResult& result, std::vector<sensors::LidarPoint>& out) {
  check_removal_mask(result, points.size());
  out.clear();
  out.reserve(points.size() - result.n_removed);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!result.removed[i]) out.push_back(points[i]);
  }
}

void keep_static_points(std::vector<sensors::LidarPoint>& points, const DynamicRemovalResult& result) {
  check_removal_mask(result, points.size());
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!result.removed[i]) points[kept++] = points[i];
  }
  points.resize(kept);
}

void preprocess_lidar(const sensors::LidarScan& scan, const PoseTrajectory& trajectory,
                      const sensors::RadarScan* radar, const RadarFrame* radar_frame,
                      const Eigen::Isometry3d& T_body_lidar, const Eigen::Isometry3d& T_body_radar,
                      const DynamicRemovalConfig& config, LidarPreprocessResult& out) {
  const RadarFrameInput one{radar, radar_frame};
  preprocess_lidar(scan, trajectory, std::span<const RadarFrameInput>(&one, 1), T_body_lidar,
                   T_body_radar, config, out);
}

void preprocess_lidar(const sensors::LidarScan& scan, const PoseTrajectory& trajectory,
                      std::span<const RadarFrameInput> radar,
                      const Eigen::Isometry3d& T_body_lidar, const Eigen::Isometry3d& T_body_radar,
                      const DynamicRemovalConfig& config, LidarPreprocessResult& out) {
  deskew_scan(scan, trajectory, T_body_lidar, out.deskewed);
  out.radar_dynamic.clear();
  int cluster_offset = 0;
  for (const RadarFrameInput& in : radar) {
    if (!in.scan || !in.frame || !in.frame->segmented) continue;
    const RadarSegmentation& seg = in.frame->segmentation;
    if (seg.classes.size() != in.scan->points.size()) {
      throw std::invalid_argument("preprocess_lidar: the radar frame has " +
                                  std::to_string(seg.classes.size()) + " classes for " +
                                  std::to_string(in.scan->points.size()) + " radar points");
    }
    const Eigen::Isometry3d T_lr = T_lidar_radar(PoseAtTime(std::cref(trajectory)), in.scan->t,
                                                 scan.t_end, T_body_radar, T_body_lidar);
    std::vector<DynamicRadarPoint> aligned =
        align_radar_points(*in.scan, seg.dynamic_indices, seg.cluster, seg.radial_speed, T_lr,
                           config.predict_radial_motion ? scan.t_end - in.scan->t : 0.0);
    int max_cluster = -1;
    for (DynamicRadarPoint& p : aligned) {
      max_cluster = std::max(max_cluster, p.cluster);
      if (p.cluster >= 0) p.cluster += cluster_offset;
    }
    cluster_offset += max_cluster + 1;
    out.radar_dynamic.insert(out.radar_dynamic.end(), aligned.begin(), aligned.end());
  }
  out.removal = remove_dynamic_points(out.deskewed, out.radar_dynamic, T_body_lidar, config);
  keep_static_points(out.deskewed, out.removal, out.filtered);
}

void preprocess_lidar(const sensors::LidarScan& scan, const PoseTrajectory& trajectory,
                      const RadarTracker& tracks, const Eigen::Isometry3d& T_body_lidar,
                      const DynamicRemovalConfig& config, LidarPreprocessResult& out) {
  deskew_scan(scan, trajectory, T_body_lidar, out.deskewed);
  out.radar_dynamic.clear();
  out.motion.clear();
  tracks.objects_at(scan.t_end, trajectory.T_world_body(scan.t_end) * T_body_lidar, out.radar_dynamic,
                    out.motion);
  out.removal = remove_dynamic_points(out.deskewed, out.radar_dynamic, out.motion,
                                      scan.t_end - scan.t_start, T_body_lidar, config);
  keep_static_points(out.deskewed, out.removal, out.filtered);
}

}  // namespace afrlio::fusion
