#pragma once
// Synthetic data for the pre-processing tests: analytic scenes (ground, boxes that may move, a
// tunnel), a VLP-16 firing pattern cast against them from a pose at every firing instant, radar
// scans built from a known ego velocity, moving clusters and clutter. Tests may know the truth;
// the library under test never sees it.
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sensors/measurements.hpp"

namespace afrlio::test {

constexpr double kDeg = M_PI / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

// An axis-aligned box translating with a constant world velocity: occupies [lo, hi] + v t.
struct Box {
  Eigen::Vector3d lo, hi;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  int id = 0;  // > 0; 0 is reserved for the ground, -1 for the tunnel
};

inline Box static_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int id) {
  Box b;
  b.lo = lo;
  b.hi = hi;
  b.id = id;
  return b;
}

struct Scene {
  std::optional<double> ground_z = 0.0;
  std::vector<Box> boxes;
  // Optional tunnel: the inside of an infinite cylinder along world x, axis at (y, z) = (0, tunnel_z).
  std::optional<double> tunnel_radius;
  double tunnel_z = 0.0;
};

struct Hit {
  double range = kInf;
  int id = -100;  // -100: nothing
};

inline double ray_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
                      const Eigen::Vector3d& hi) {
  double t0 = 0.0, t1 = kInf;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < lo[a] || o[a] > hi[a]) return kInf;
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return kInf;
  }
  return t0 > 1e-9 ? t0 : kInf;
}

inline Hit cast(const Scene& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t) {
  Hit h;
  if (s.ground_z && d.z() < -1e-12) {
    const double r = (*s.ground_z - o.z()) / d.z();
    if (r > 0.0 && r < h.range) h = {r, 0};
  }
  for (const Box& b : s.boxes) {
    const double r = ray_box(o, d, b.lo + b.velocity * t, b.hi + b.velocity * t);
    if (r < h.range) h = {r, b.id};
  }
  if (s.tunnel_radius) {
    // |(o + r d)_yz - (0, z0)| = R, from inside: the positive root.
    const Eigen::Vector2d oy(o.y(), o.z() - s.tunnel_z), dy(d.y(), d.z());
    const double a = dy.squaredNorm(), b = 2.0 * oy.dot(dy),
                 c = oy.squaredNorm() - *s.tunnel_radius * *s.tunnel_radius;
    if (a > 1e-12) {
      const double disc = b * b - 4 * a * c;
      if (disc >= 0.0) {
        const double r = (-b + std::sqrt(disc)) / (2 * a);
        if (r > 0.0 && r < h.range) h = {r, -1};
      }
    }
  }
  return h;
}

// VLP-16 firing pattern (anchors.md): laser order and timing; ring 0 = -15 deg.
inline double vlp16_elevation_deg(int laser) {
  return (laser % 2 == 0) ? -15.0 + laser : 1.0 + (laser - 1);
}

struct ScanTruth {
  std::vector<int> id;                  // per point: what it hit
  std::vector<Eigen::Vector3d> world;   // per point: the exact world hit point
};

// One VLP-16 revolution from t_start; T_world_lidar(t) is the sensor pose at each firing.
inline sensors::LidarScan vlp16_scan(const Scene& scene,
                                     const std::function<Eigen::Isometry3d(double)>& T_world_lidar,
                                     double t_start, double range_noise, std::mt19937_64& rng,
                                     ScanTruth* truth = nullptr, int firings = 1808,
                                     double max_range = 100.0) {
  sensors::LidarScan scan;
  scan.t_start = t_start;
  scan.points.reserve(firings * 16);
  std::normal_distribution<double> noise(0.0, range_noise);
  double last = t_start;
  for (int k = 0; k < firings; ++k) {
    const double az = 2.0 * M_PI * k / firings;
    for (int l = 0; l < 16; ++l) {
      const double dt = 55.296e-6 * k + 2.304e-6 * l;
      const double t = t_start + dt;
      const double el = vlp16_elevation_deg(l) * kDeg;
      const Eigen::Vector3d d_l(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const Eigen::Isometry3d T = T_world_lidar(t);
      const Eigen::Vector3d o = T.translation();
      const Eigen::Vector3d d = T.linear() * d_l;
      const Hit h = cast(scene, o, d, t);
      if (!(h.range >= 1.0 && h.range <= max_range)) continue;
      const double r = h.range + (range_noise > 0.0 ? noise(rng) : 0.0);
      sensors::LidarPoint p;
      p.x = static_cast<float>(r * d_l.x());
      p.y = static_cast<float>(r * d_l.y());
      p.z = static_cast<float>(r * d_l.z());
      p.ring = static_cast<std::uint16_t>((vlp16_elevation_deg(l) + 15.0) / 2.0);
      p.time = static_cast<float>(dt);
      p.intensity = 100.f;
      scan.points.push_back(p);
      last = t;
      if (truth) {
        truth->id.push_back(h.id);
        truth->world.push_back(o + h.range * d);
      }
    }
  }
  scan.t_end = t_start + 55.296e-6 * (firings - 1) + 2.304e-6 * 15;
  (void)last;
  return scan;
}

// Radar detection of a point at x (radar frame) moving with v_target (radar axes) seen from a
// radar moving with v_radar: doppler = (v_target - v_radar) . u (anchors.md).
inline sensors::RadarPoint radar_point(const Eigen::Vector3d& x, const Eigen::Vector3d& v_target,
                                       const Eigen::Vector3d& v_radar, double doppler_noise,
                                       std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, doppler_noise);
  const Eigen::Vector3d u = x.normalized();
  sensors::RadarPoint p;
  p.x = static_cast<float>(x.x());
  p.y = static_cast<float>(x.y());
  p.z = static_cast<float>(x.z());
  p.doppler = static_cast<float>((v_target - v_radar).dot(u) + (doppler_noise > 0 ? n(rng) : 0.0));
  p.snr = 20.f;
  return p;
}

// A random direction inside the radar field of view, at range r.
inline Eigen::Vector3d radar_direction(std::mt19937_64& rng, double az_deg = 75.0, double el_deg = 15.0) {
  std::uniform_real_distribution<double> az(-az_deg * kDeg, az_deg * kDeg), el(-el_deg * kDeg, el_deg * kDeg);
  const double a = az(rng), e = el(rng);
  return Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
}

enum class RadarTruth { kStatic, kDynamic, kClutter, kGhost };

struct RadarSceneConfig {
  int n_static = 200;
  int n_pedestrians = 6;
  int points_per_pedestrian = 5;
  int n_cars = 2;
  int points_per_car = 10;
  int n_clutter = 10;
  int n_ghosts = 0;             // static points mirrored under the ground
  double doppler_noise = 0.05;
  double radar_height = 0.6;    // above the ground
  bool tangential_allowed = true;  // pedestrians may walk across the line of sight
};

struct RadarSceneTruth {
  std::vector<RadarTruth> kind;
  std::vector<int> object;  // per point: object id (>= 0) for dynamic points, else -1
};

// A crowded radar scan: static world points (many on the ground plane), pedestrians and cars as
// small blobs with their own velocity, clutter with random Doppler, and optional ground ghosts.
inline sensors::RadarScan radar_scene(const Eigen::Vector3d& v_radar, const RadarSceneConfig& c,
                                      std::mt19937_64& rng, RadarSceneTruth* truth) {
  sensors::RadarScan scan;
  std::uniform_real_distribution<double> range(3.0, 60.0), unit(0.0, 1.0);
  std::normal_distribution<double> jitter(0.0, 1.0);
  auto add = [&](const sensors::RadarPoint& p, RadarTruth k, int obj) {
    scan.points.push_back(p);
    if (truth) {
      truth->kind.push_back(k);
      truth->object.push_back(obj);
    }
  };
  std::vector<Eigen::Vector3d> statics;
  for (int i = 0; i < c.n_static; ++i) {
    Eigen::Vector3d x = radar_direction(rng) * range(rng);
    if (x.z() < -c.radar_height) x *= -c.radar_height / x.z();  // on the ground
    statics.push_back(x);
    add(radar_point(x, Eigen::Vector3d::Zero(), v_radar, c.doppler_noise, rng), RadarTruth::kStatic, -1);
  }
  int obj = 0;
  auto blob = [&](double size_xy, double height, double speed_lo, double speed_hi, int npts) {
    const Eigen::Vector3d dir = radar_direction(rng, 60.0, 0.0);
    const double r = 4.0 + unit(rng) * 30.0;
    const Eigen::Vector3d base = dir * r + Eigen::Vector3d(0, 0, -c.radar_height);
    const double heading = unit(rng) * 2 * M_PI;
    const double speed = speed_lo + unit(rng) * (speed_hi - speed_lo);
    Eigen::Vector3d v(std::cos(heading) * speed, std::sin(heading) * speed, 0.0);
    if (!c.tangential_allowed) {
      // Keep the radial component at least half the speed.
      const double radial = v.dot(dir);
      if (std::abs(radial) < 0.5 * speed) v = dir * (radial >= 0 ? 0.7 : -0.7) * speed + 0.7 * (v - radial * dir);
    }
    for (int k = 0; k < npts; ++k) {
      const Eigen::Vector3d x = base + Eigen::Vector3d(jitter(rng) * size_xy * 0.3, jitter(rng) * size_xy * 0.3,
                                                       0.2 * height + unit(rng) * 0.7 * height);
      add(radar_point(x, v, v_radar, c.doppler_noise, rng), RadarTruth::kDynamic, obj);
    }
    ++obj;
  };
  for (int i = 0; i < c.n_pedestrians; ++i) blob(0.5, 1.8, 1.0, 1.6, c.points_per_pedestrian);
  for (int i = 0; i < c.n_cars; ++i) blob(2.0, 1.5, 4.0, 10.0, c.points_per_car);
  std::uniform_real_distribution<double> dop(-15.0, 15.0);
  for (int i = 0; i < c.n_clutter; ++i) {
    const Eigen::Vector3d x = radar_direction(rng) * range(rng);
    sensors::RadarPoint p = radar_point(x, Eigen::Vector3d::Zero(), v_radar, 0.0, rng);
    p.doppler = static_cast<float>(dop(rng));
    add(p, RadarTruth::kClutter, -1);
  }
  for (int i = 0; i < c.n_ghosts && !statics.empty(); ++i) {
    // Mirror of a static point about the ground plane z = -radar_height (a multipath ghost),
    // seen at its mirrored line of sight.
    Eigen::Vector3d x = statics[i % statics.size()];
    if (x.z() <= -c.radar_height + 0.5) x.z() += 1.5;  // mirror something above the ground
    x.z() = -2.0 * c.radar_height - x.z();
    add(radar_point(x, Eigen::Vector3d::Zero(), v_radar, c.doppler_noise, rng), RadarTruth::kGhost, -1);
  }
  return scan;
}

}  // namespace afrlio::test
