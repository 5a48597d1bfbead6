#include "fusion/lidar_features.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Core>

namespace afrlio::fusion {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

void check(bool ok, const char* name, double value) {
  if (ok) return;
  std::ostringstream os;
  os << "LidarFeatureConfig." << name << " = " << value << " is out of range";
  throw std::invalid_argument(os.str());
}

// Classifies one contiguous run of a ring (indices into the cloud, positions in order).
void classify_segment(const std::vector<int>& idx, const std::vector<Eigen::Vector3d>& x,
                      std::vector<Eigen::Vector3d>& prefix, const LidarFeatureConfig& c,
                      LidarFeatures& out) {
  const int m = static_cast<int>(x.size());
  const int h_min = c.min_half_points;
  if (m < 2 * h_min + 1) return;
  prefix.resize(m + 1);
  prefix[0].setZero();
  for (int i = 0; i < m; ++i) prefix[i + 1] = prefix[i] + x[i];
  const double L2 = c.half_window_length * c.half_window_length;
  // Both arms must span the window length (or hit the cap / the segment end).
  auto short_arm = [&](int i, int h) {
    return (x[i - h] - x[i]).squaredNorm() < L2 || (x[i + h] - x[i]).squaredNorm() < L2;
  };
  int h = h_min;
  for (int i = h_min; i < m - h_min; ++i) {
    const int h_cap = std::min({c.max_half_points, i, m - 1 - i});
    // The window of the previous point is a good start: shrink, then grow.
    h = std::clamp(h, h_min, h_cap);
    while (h > h_min && !short_arm(i, h - 1)) --h;
    while (h < h_cap && short_arm(i, h)) ++h;
    const Eigen::Vector3d mL = (prefix[i] - prefix[i - h]) / h;
    const Eigen::Vector3d mR = (prefix[i + h + 1] - prefix[i + 1]) / h;
    const Eigen::Vector3d xc = (x[i - 1] + x[i] + x[i + 1]) / 3.0;
    const double chord = (mR - mL).norm();
    if (!(chord > 0.0)) continue;
    const double s = (mL + mR - 2.0 * xc).norm() / chord;
    const int k = idx[i];
    ++out.n_valid;
    out.smoothness[k] = static_cast<float>(s);
    if (s > c.edge_threshold) {
      out.type[k] = FeatureType::kEdge;
    } else if (s < c.planar_threshold) {
      out.type[k] = FeatureType::kPlanar;
    }
  }
}

}  // namespace

void validate(const LidarFeatureConfig& c) {
  check(c.min_half_points >= 1, "min_half_points", c.min_half_points);
  check(c.max_half_points >= c.min_half_points, "max_half_points", c.max_half_points);
  check(c.half_window_length >= 0.0, "half_window_length", c.half_window_length);
  check(c.planar_threshold >= 0.0, "planar_threshold", c.planar_threshold);
  check(c.edge_threshold >= c.planar_threshold, "edge_threshold", c.edge_threshold);
  check(c.max_azimuth_gap_deg > 0.0, "max_azimuth_gap_deg", c.max_azimuth_gap_deg);
  check(c.range_jump_abs >= 0.0, "range_jump_abs", c.range_jump_abs);
  check(c.range_jump_rel >= 0.0, "range_jump_rel", c.range_jump_rel);
  check(c.min_range >= 0.0, "min_range", c.min_range);
  check(c.max_range > c.min_range, "max_range", c.max_range);
}

LidarFeatures extract_features(std::span<const sensors::LidarPoint> points,
                               const LidarFeatureConfig& c) {
  LidarFeatures out;
  FeatureScratch scratch;
  extract_features(points, c, out, scratch);
  return out;
}

void extract_features(std::span<const sensors::LidarPoint> points, const LidarFeatureConfig& c,
                      LidarFeatures& out, FeatureScratch& scratch) {
  validate(c);
  out.n_points = points.size();
  out.n_valid = 0;
  out.type.assign(points.size(), FeatureType::kNone);
  out.smoothness.assign(points.size(), -1.0f);
  out.edge_indices.clear();
  out.planar_indices.clear();
  if (points.empty()) return;

  // Rings keep the firing order.
  int max_ring = 0;
  for (const auto& p : points) max_ring = std::max<int>(max_ring, p.ring);
  std::vector<std::vector<int>>& rings = scratch.rings;
  if (rings.size() < static_cast<std::size_t>(max_ring) + 1) rings.resize(static_cast<std::size_t>(max_ring) + 1);
  for (std::vector<int>& ring : rings) ring.clear();
  for (std::size_t i = 0; i < points.size(); ++i) rings[points[i].ring].push_back(static_cast<int>(i));

  // Azimuth step test without atan2: the angle between consecutive horizontal directions is at
  // most max_gap when their normalised dot product is at least cos(max_gap).
  const double cos_gap = std::cos(std::min(c.max_azimuth_gap_deg * kDegToRad, M_PI));
  std::vector<int>& seg_idx = scratch.segment_indices;
  std::vector<Eigen::Vector3d>& seg_x = scratch.segment_points;
  std::vector<Eigen::Vector3d>& prefix = scratch.prefix;
  for (const std::vector<int>& ring : rings) {
    seg_idx.clear();
    seg_x.clear();
    Eigen::Vector2d last_xy = Eigen::Vector2d::Zero();
    double last_r = 0.0, last_rho = 0.0;
    for (int k : ring) {
      const auto& p = points[k];
      const Eigen::Vector3d x(p.x, p.y, p.z);
      const double r = x.norm();
      const bool usable = x.allFinite() && r >= c.min_range && r <= c.max_range;
      const double rho = std::sqrt(x.x() * x.x() + x.y() * x.y());  // no overflow at LiDAR ranges; hypot costs 5x
      const bool contiguous =
          usable && !seg_x.empty() && x.head<2>().dot(last_xy) >= cos_gap * rho * last_rho &&
          std::abs(r - last_r) <= std::max(c.range_jump_abs, c.range_jump_rel * r);
      if (!contiguous) {
        classify_segment(seg_idx, seg_x, prefix, c, out);
        seg_idx.clear();
        seg_x.clear();
      }
      if (!usable) continue;
      seg_idx.push_back(k);
      seg_x.push_back(x);
      last_xy = x.head<2>();
      last_rho = rho;
      last_r = r;
    }
    classify_segment(seg_idx, seg_x, prefix, c, out);
  }
  // Each point is classified once, so one pass in index order lists them sorted.
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (out.type[k] == FeatureType::kEdge) out.edge_indices.push_back(static_cast<int>(k));
    if (out.type[k] == FeatureType::kPlanar) out.planar_indices.push_back(static_cast<int>(k));
  }
}

}  // namespace afrlio::fusion
