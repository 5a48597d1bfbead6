#include "fusion/lidar_precipitation_filter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace afrlio::fusion {
namespace {

constexpr std::uint32_t kNone = 0xffffffffu;
// 1 / cos(15 deg): azimuth differences exceed angular ones by up to this on the VLP-16's
// outermost rings, with a margin.
constexpr double kAzimuthSlack = 1.05;

bool finite_xyz(const sensors::LidarPoint& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

float range2(const sensors::LidarPoint& p) { return p.x * p.x + p.y * p.y + p.z * p.z; }

void require(bool ok, const std::string& field, double value, const char* what) {
  if (!ok)
    throw std::invalid_argument("PrecipitationFilterConfig: " + field + " must be " + what + ", got " +
                                std::to_string(value) + ".");
}

}  // namespace

void validate(const PrecipitationFilterConfig& c) {
  require(std::isfinite(c.max_intensity) && c.max_intensity >= 0.0f, "max_intensity", c.max_intensity,
          "finite and at least 0");
  require(std::isfinite(c.max_range) && c.max_range > 0.0 && c.max_range <= 1000.0, "max_range", c.max_range,
          "in (0, 1000] m");
  require(std::isfinite(c.radius_multiplier) && c.radius_multiplier >= 0.0 && c.radius_multiplier <= 100.0,
          "radius_multiplier", c.radius_multiplier, "in [0, 100]");
  require(std::isfinite(c.azimuth_resolution) && c.azimuth_resolution > 0.0 && c.azimuth_resolution < 0.5,
          "azimuth_resolution", c.azimuth_resolution, "in (0, 0.5) rad");
  require(std::isfinite(c.min_radius) && c.min_radius > 0.0 && c.min_radius <= 10.0, "min_radius", c.min_radius,
          "in (0, 10] m");
  require(c.min_neighbours >= 1 && c.min_neighbours <= 1000, "min_neighbours", c.min_neighbours, "in 1..1000");
  require(std::isfinite(c.ring_spacing) && c.ring_spacing > 0.0 && c.ring_spacing < 0.5, "ring_spacing",
          c.ring_spacing, "in (0, 0.5) rad");
}

PrecipitationFilter::PrecipitationFilter(const PrecipitationFilterConfig& config)
    : config_((validate(config), config)) {}

double PrecipitationFilter::search_radius(double range) const {
  return std::max(config_.min_radius, config_.radius_multiplier * config_.azimuth_resolution * range);
}

void PrecipitationFilter::build_image(std::span<const sensors::LidarPoint> points) {
  const std::size_t n = points.size();
  ring_begin_.assign(kMaxRings + 1, 0);
  slot_.assign(n, kNone);
  for (const sensors::LidarPoint& p : points) {
    if (p.ring >= kMaxRings)
      throw std::invalid_argument("PrecipitationFilter: a LiDAR point has ring " + std::to_string(p.ring) +
                                  ", beyond the " + std::to_string(kMaxRings) + " rings it handles.");
    if (finite_xyz(p)) ++ring_begin_[p.ring + 1u];
  }
  for (int k = 0; k < kMaxRings; ++k) ring_begin_[k + 1] += ring_begin_[k];
  entries_.resize(ring_begin_[kMaxRings]);
  // Stable scatter by ring, the entries written with it (ring_begin_[k] walks to the end of ring
  // k, then is shifted back).
  auto place = [&](std::size_t e, std::uint32_t i) {
    const sensors::LidarPoint& p = points[i];
    entries_[e] = Entry{p.x, p.y, p.z, p.time};
    slot_[i] = static_cast<std::uint32_t>(e);
  };
  for (std::size_t i = 0; i < n; ++i)
    if (finite_xyz(points[i])) place(ring_begin_[points[i].ring]++, static_cast<std::uint32_t>(i));
  for (int k = kMaxRings; k > 0; --k) ring_begin_[k] = ring_begin_[k - 1];
  ring_begin_[0] = 0;
  // Each ring in time order: the firing order already, usually; otherwise sorted stably and its
  // entries written again.
  bool have_order = false;
  for (int k = 0; k < kMaxRings; ++k) {
    const std::size_t begin = ring_begin_[k], end = ring_begin_[k + 1];
    const auto by_entry_time = [](const Entry& a, const Entry& b) { return a.time < b.time; };
    if (std::is_sorted(entries_.begin() + begin, entries_.begin() + end, by_entry_time)) continue;
    // Every entry's point, recovered from the slots once, at the first unsorted ring (rarely
    // needed: no copy of every index is kept for it). A sorted ring's entries are placed in the
    // order written here, so it stays the inverse of slot_.
    if (!have_order) {
      order_.resize(entries_.size());
      for (std::size_t i = 0; i < n; ++i) {
        if (slot_[i] != kNone) order_[slot_[i]] = static_cast<std::uint32_t>(i);
      }
      have_order = true;
    }
    const auto by_time = [&](std::uint32_t a, std::uint32_t b) { return points[a].time < points[b].time; };
    std::stable_sort(order_.begin() + begin, order_.begin() + end, by_time);
    for (std::size_t e = begin; e < end; ++e) place(e, order_[e]);
  }
}

int PrecipitationFilter::count_in_ring(const sensors::LidarPoint& p, float radius2, std::size_t ring,
                                       std::ptrdiff_t centre, std::ptrdiff_t steps, int count, int enough) const {
  const std::ptrdiff_t begin = ring_begin_[ring], size = std::ptrdiff_t(ring_begin_[ring + 1]) - begin;
  if (size == 0) return count;
  auto near = [&](std::ptrdiff_t k) {
    const Entry& e = entries_[static_cast<std::size_t>(begin + k)];
    const float dx = e.x - p.x, dy = e.y - p.y, dz = e.z - p.z;
    return dx * dx + dy * dy + dz * dz <= radius2;
  };
  if (2 * steps + 1 >= size) {  // the window covers the whole ring
    for (std::ptrdiff_t k = 0; k < size && count < enough; ++k) count += near(k) ? 1 : 0;
    return count;
  }
  // The ring is a circle: the window wraps round the scan's seam.
  std::ptrdiff_t k = centre - steps;
  if (k < 0) k += size;
  for (std::ptrdiff_t left = 2 * steps + 1; left > 0 && count < enough; --left) {
    if (k >= size) k -= size;
    count += near(k++) ? 1 : 0;
  }
  return count;
}

std::size_t PrecipitationFilter::classify(std::span<const sensors::LidarPoint> points,
                                          std::vector<std::uint8_t>& is_flake) {
  is_flake.assign(points.size(), 0);
  if (points.empty()) return 0;
  build_image(points);
  const float max_r2 = static_cast<float>(config_.max_range * config_.max_range);
  const int enough = config_.min_neighbours + 1;  // the point itself is in the image
  std::size_t n = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const sensors::LidarPoint& p = points[i];
    if (slot_[i] == kNone || !(p.intensity <= config_.max_intensity)) continue;
    const float r2 = range2(p);
    if (r2 > max_r2) continue;
    const double r = std::sqrt(double(r2));
    const double radius = search_radius(r);
    // Every point within `radius` is within this angle of p's direction.
    const double angle = radius >= r ? std::numbers::pi / 2.0 : std::asin(radius / r);
    const auto steps = static_cast<std::ptrdiff_t>(std::ceil(angle * kAzimuthSlack / config_.azimuth_resolution)) + 1;
    const auto radius2 = static_cast<float>(radius * radius);
    const std::size_t ring = p.ring;
    int count = count_in_ring(p, radius2, ring, std::ptrdiff_t(slot_[i]) - std::ptrdiff_t(ring_begin_[ring]), steps, 0,
                              enough);
    // Other rings only within the angle (2 deg apart on a VLP-16: within 3 m for the defaults),
    // each entered at the firing nearest p's time.
    const auto rings = static_cast<std::ptrdiff_t>(std::floor(angle / config_.ring_spacing));
    for (std::ptrdiff_t m = 1; m <= rings && count < enough; ++m) {
      for (const std::ptrdiff_t k : {std::ptrdiff_t(ring) - m, std::ptrdiff_t(ring) + m}) {
        if (k < 0 || k >= kMaxRings || count >= enough) continue;
        const auto first = entries_.begin() + ring_begin_[k], last = entries_.begin() + ring_begin_[k + 1];
        const auto at = std::lower_bound(first, last, p.time, [](const Entry& e, float t) { return e.time < t; });
        count = count_in_ring(p, radius2, static_cast<std::size_t>(k), at - first, steps + 1, count, enough);
      }
    }
    if (count < enough) {
      is_flake[i] = 1;
      ++n;
    }
  }
  return n;
}

std::size_t PrecipitationFilter::apply(std::vector<sensors::LidarPoint>& points, std::vector<int>* parallel) {
  if (!config_.enabled) return 0;
  if (parallel && parallel->size() != points.size())
    throw std::invalid_argument("PrecipitationFilter::apply: the parallel vector has " +
                                std::to_string(parallel->size()) + " entries for " +
                                std::to_string(points.size()) + " points.");
  const std::size_t removed = classify(points, mask_);
  if (removed == 0) return 0;
  std::size_t out = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (mask_[i] != 0) continue;
    points[out] = points[i];
    if (parallel) (*parallel)[out] = (*parallel)[i];
    ++out;
  }
  points.resize(out);
  if (parallel) parallel->resize(out);
  return removed;
}

std::size_t remove_precipitation(std::vector<sensors::LidarPoint>& points, const PrecipitationFilterConfig& config,
                                 std::vector<int>* parallel) {
  PrecipitationFilter filter(config);
  return filter.apply(points, parallel);
}

}  // namespace afrlio::fusion
