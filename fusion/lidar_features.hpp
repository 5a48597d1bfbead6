#pragma once
// Edge and planar points of a LiDAR scan, for the degradation test (paper III-C: "we extract
// feature points from the LiDAR data. When the proportion of feature points consistently drops
// below one percent of the total point cloud, the robot is considered to enter a degraded
// environment"). LOAM-style smoothness along each ring, on a metric window so that the 3 cm range
// noise of a VLP-16 does not read as structure; windows never cross a gap (missing returns) or an
// occlusion boundary (range jump), so such points are neither edge nor planar.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "fusion/preprocess_config.hpp"
#include "sensors/measurements.hpp"

namespace afrlio::fusion {

enum class FeatureType : std::uint8_t { kNone = 0, kPlanar = 1, kEdge = 2 };

struct LidarFeatures {
  std::vector<FeatureType> type;     // per input point
  std::vector<float> smoothness;     // per input point: c, or -1 when no window was available
  std::vector<int> edge_indices, planar_indices;
  std::size_t n_points = 0;  // the whole cloud
  std::size_t n_valid = 0;   // points with a complete window

  double edge_ratio() const { return n_points ? double(edge_indices.size()) / n_points : 0.0; }
  double planar_ratio() const { return n_points ? double(planar_indices.size()) / n_points : 0.0; }
  double feature_ratio() const { return edge_ratio() + planar_ratio(); }
};

// points in firing order (within a ring, azimuth order), e.g. a deskewed, filtered scan.
// Throws std::invalid_argument on a bad config.
LidarFeatures extract_features(std::span<const sensors::LidarPoint> points,
                               const LidarFeatureConfig& config);

// What extract_features() works in, kept from scan to scan by a caller that runs it per frame.
struct FeatureScratch {
  std::vector<std::vector<int>> rings;  // point indices per ring, firing order
  std::vector<int> segment_indices;
  std::vector<Eigen::Vector3d> segment_points, prefix;
};

// The same into `out` (overwritten) with reused buffers: no allocation once they have grown.
void extract_features(std::span<const sensors::LidarPoint> points, const LidarFeatureConfig& config,
                      LidarFeatures& out, FeatureScratch& scratch);

void validate(const LidarFeatureConfig& config);

}  // namespace afrlio::fusion
