#pragma once
// Removal of snowflake returns from a LiDAR scan (issue 8, the R_A2 snowy scene), after LIOR
// (low-intensity outlier removal, Park et al. 2020) with DROR's search radius (dynamic radius
// outlier removal, Charron et al. 2018): a point is taken for a flake, and removed, when
//   (1) its intensity is at most max_intensity (LIOR's first stage),
//   (2) it lies within max_range of the sensor, and
//   (3) it has fewer than min_neighbours other points of the scan within
//         R(r) = max(min_radius, radius_multiplier * azimuth_resolution * r)        (DROR)
//       of it, r its range (the radius grows with the point spacing of a spinning sensor).
// Why this separates flakes from surfaces (sensors/lidar_precipitation.hpp): a flake is far
// smaller than the beam and intercepts a small share of it, so its calibrated intensity is
// 100 rho D^2 / d(r)^2, about 1 at 1 m and 0 beyond a few metres for 3 mm flakes of reflectivity
// 0.25 in the VLP-16's 11 mm beam; and each firing meets its own flakes, so a flake return has no
// neighbour at its range on the adjacent firings of its ring or on the next rings, while a
// surface is sampled every 0.2 deg along a ring. Surfaces dark enough to pass (1) are far
// asphalt at grazing incidence, which (2) keeps and (3) keeps while its ring is dense.
// Uses only what a VLP-16 reports (x, y, z, intensity, ring, time). The neighbour search is
// exact and runs on the scan's own structure (a range image): a point within R of a point at
// range r is within asin(R / r) of its direction, so it lies on the rings within that elevation
// and among the firings within that azimuth, which are found per ring in time order (a spinning
// sensor's azimuth grows with time; one return per laser and firing, the VLP-16's strongest-
// return mode). About 7 firings either side on the point's own ring; the next rings only within
// 3 m. Allocation-free once warm.
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

#include "sensors/measurements.hpp"

namespace afrlio::fusion {

// Defaults measured on scenarios/snowy_campus.yaml at 0.1, 0.5 and 1 mm/h (the first 20 s, scored
// by tests/fusion_precip/precip_probe against what the simulator knows of each return): flake
// recall 0.9997 / 0.998 / 0.993, surface points removed 0.002% / 0.004% / 0.04%.
struct PrecipitationFilterConfig {
  // On by default: in clear weather it removes under one isolated dark point per scan and leaves
  // the clear, smoke and tunnel odometry gates passing.
  bool enabled = true;
  // LIOR's intensity threshold, in the driver's 0..255 calibrated units: flake returns are 0-2
  // (at most 100 * 0.25 * (3 mm / 11 mm)^2 = 1.9 before the pulse fluctuation; measured at
  // 0.1 mm/h: 72% read 0, 27% 1, 1% 2).
  float max_intensity = 2.0f;
  // m; farther points are kept: a flake outshines the target behind it only within a few metres
  // and none is seen beyond about 17 m.
  double max_range = 20.0;
  // DROR's radius: multiplier times the horizontal angular resolution times the range (a
  // VLP-16 at 10 Hz fires every 0.2 deg), with a floor that covers the range noise of two
  // neighbouring returns (sqrt(2) x 3 cm, 2.4 sigma) near the sensor. 7, not Charron's 3: the
  // flakes themselves take the place of surface returns (a quarter of the firings at 0.5 mm/h),
  // which thins a dark ground ring at grazing incidence (the 13 m ring, intensity 1) until its
  // points look isolated; at 0.5 mm/h 3 (and a 0.15 m floor) removed 0.7% of the surface points, 7
  // removes 0.004%.
  double radius_multiplier = 7.0;
  double azimuth_resolution = 0.2 * std::numbers::pi / 180.0;  // rad
  // m; a wider floor finds near flakes neighbours among each other: recall at 1 mm/h 0.94 with
  // 0.15, 0.993 with 0.10.
  double min_radius = 0.10;
  // rad, the elevation step between consecutive rings (VLP-16: 2 deg, rings numbered from the
  // lowest beam up as the ROS driver does).
  double ring_spacing = 2.0 * std::numbers::pi / 180.0;
  // Fewer neighbours than this within the radius: isolated (DROR's k_min).
  int min_neighbours = 3;
};

// Throws std::invalid_argument naming the field and the value when the configuration is not usable.
void validate(const PrecipitationFilterConfig& config);

class PrecipitationFilter {
 public:
  explicit PrecipitationFilter(const PrecipitationFilterConfig& config);  // validates it

  // is_flake[i] = 1 when points[i] is taken for precipitation (ignores config.enabled). Returns
  // how many. Non-finite points are never flakes and never neighbours. Throws
  // std::invalid_argument for a ring number of kMaxRings or more.
  std::size_t classify(std::span<const sensors::LidarPoint> points, std::vector<std::uint8_t>& is_flake);
  // Removes the flakes in place, keeping the order of the rest; `parallel`, when given, must have
  // one entry per point and is compacted the same way (an index into an original scan). Returns
  // how many were removed (0 when the filter is disabled). Throws std::invalid_argument when
  // `parallel` has another size.
  std::size_t apply(std::vector<sensors::LidarPoint>& points, std::vector<int>* parallel = nullptr);

  // The neighbour search radius R(r) at range r.
  double search_radius(double range) const;
  const PrecipitationFilterConfig& config() const { return config_; }

 static constexpr int kMaxRings = 256;

 private:
  struct Entry {
    float x, y, z, time;
  };
  void build_image(std::span<const sensors::LidarPoint> points);
  int count_in_ring(const sensors::LidarPoint& p, float radius2, std::size_t ring, std::ptrdiff_t centre,
                    std::ptrdiff_t steps, int count, int enough) const;

  PrecipitationFilterConfig config_;
  // Buffers reused from scan to scan: the finite points ring by ring in time order.
  std::vector<std::uint32_t> ring_begin_;  // entries of ring k: ring_begin_[k] .. ring_begin_[k + 1]
  std::vector<Entry> entries_;
  std::vector<std::uint32_t> slot_;        // entry of each input point (kNone if not finite)
  std::vector<std::uint32_t> order_;       // the point of each entry (built only if a ring is unsorted)
  std::vector<std::uint8_t> mask_;
};

// One-shot form of PrecipitationFilter::apply (allocates its buffers per call).
std::size_t remove_precipitation(std::vector<sensors::LidarPoint>& points, const PrecipitationFilterConfig& config,
                                 std::vector<int>* parallel = nullptr);

}  // namespace afrlio::fusion
