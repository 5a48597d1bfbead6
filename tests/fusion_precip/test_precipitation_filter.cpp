// The precipitation filter (fusion/lidar_precipitation_filter.hpp) on synthetic VLP-16-like scans
// (16 rings 2 deg apart, a firing every 0.2 deg, one return per beam): what it removes (dark,
// near, isolated returns), what it keeps (surfaces, bright or far points), the neighbour search
// against brute force, the parallel index, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "fusion/lidar_precipitation_filter.hpp"
#include "tests/fusion_precip/synthetic_beam.hpp"

namespace afrlio::fusion {
namespace {

using sensors::LidarPoint;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kFirings = 1800;  // 0.2 deg apart

// The return of beam (ring, firing) at `range`.
LidarPoint beam(double range, int ring, int firing, float intensity) {
  const double el = (-15.0 + 2.0 * ring) * kDeg, az = 0.2 * kDeg * firing;
  return precip_test::beam_return(range, el, az, ring, firing, intensity);
}

// A wall x = d seen over |y| < half, with range noise; each beam answered instead by a flake
// (intensity 0-1, 1.5-9.5 m) with probability `flake_share`. Firing order (time, then ring).
struct Scan {
  std::vector<LidarPoint> points;
  std::vector<bool> flake;
};
Scan wall(double d, double half, float intensity, double flake_share, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, 0.03);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scan s;
  const int f_max = static_cast<int>(std::atan2(half, d) / (0.2 * kDeg));
  for (int f = -f_max; f <= f_max; ++f) {
    for (int ring = 0; ring < 16; ++ring) {
      const double el = (-15.0 + 2.0 * ring) * kDeg, az = 0.2 * kDeg * f;
      const bool flake = u(rng) < flake_share;
      const double r = flake ? 1.5 + 8.0 * u(rng) : d / (std::cos(az) * std::cos(el)) + noise(rng);
      s.points.push_back(beam(r, ring, (f + kFirings) % kFirings, flake ? static_cast<float>(u(rng) < 0.3) : intensity));
      s.flake.push_back(flake);
    }
  }
  return s;
}

int brute_force_neighbours(const std::vector<LidarPoint>& pts, std::size_t i, double radius) {
  int n = 0;
  for (std::size_t j = 0; j < pts.size(); ++j) {
    if (j == i) continue;
    const double dx = pts[j].x - pts[i].x, dy = pts[j].y - pts[i].y, dz = pts[j].z - pts[i].z;
    n += dx * dx + dy * dy + dz * dz <= radius * radius ? 1 : 0;
  }
  return n;
}

TEST(PrecipitationFilter, RadiusGrowsWithRangeAboveItsFloor) {
  PrecipitationFilterConfig c;
  const PrecipitationFilter f(c);
  EXPECT_DOUBLE_EQ(f.search_radius(1.0), c.min_radius);
  EXPECT_NEAR(f.search_radius(20.0), c.radius_multiplier * c.azimuth_resolution * 20.0, 1e-12);
  EXPECT_GT(f.search_radius(20.0), f.search_radius(15.0));
}

TEST(PrecipitationFilter, RemovesFlakesInFrontOfAWallAndKeepsTheWall) {
  std::mt19937_64 rng(3);
  const Scan s = wall(12.0, 8.0, 30.0f, 0.06, rng);
  PrecipitationFilter f{PrecipitationFilterConfig{}};
  std::vector<std::uint8_t> is_flake;
  f.classify(s.points, is_flake);
  std::size_t flakes = 0, removed = 0, wall_removed = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    flakes += s.flake[i];
    if (s.flake[i]) removed += is_flake[i];
    else wall_removed += is_flake[i];
  }
  ASSERT_GT(flakes, 200u);
  EXPECT_EQ(wall_removed, 0u);
  EXPECT_GE(double(removed), 0.98 * double(flakes));
}

TEST(PrecipitationFilter, KeepsDarkSurfacesBrightIsolatedPointsAndFarPoints) {
  std::mt19937_64 rng(5);
  std::vector<LidarPoint> pts = wall(15.0, 6.0, 1.0f, 0.0, rng).points;  // dark but dense: a surface
  const std::size_t n_wall = pts.size();
  pts.push_back(beam(4.0, 3, 900, 40.0f));   // isolated but bright: LIOR keeps it
  pts.push_back(beam(30.0, 3, 450, 0.0f));   // isolated and dark, beyond max_range
  pts.push_back(beam(3.0, 3, 1300, 2.0f));   // at the threshold: a candidate, removed
  PrecipitationFilter f{PrecipitationFilterConfig{}};
  std::vector<std::uint8_t> is_flake;
  EXPECT_EQ(f.classify(pts, is_flake), 1u);
  for (std::size_t i = 0; i < n_wall; ++i) ASSERT_EQ(is_flake[i], 0) << i;
  EXPECT_EQ(is_flake[n_wall], 0);
  EXPECT_EQ(is_flake[n_wall + 1], 0);
  EXPECT_EQ(is_flake[n_wall + 2], 1);
}

// A full revolution of dark returns in clumps (each beam dropped with probability 0.3, ranges
// 1-19 m in blocks of a few firings and rings, some near the seam): every decision must be the
// brute-force one, in firing order and shuffled.
TEST(PrecipitationFilter, NeighbourCountsAgreeWithBruteForce) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<LidarPoint> pts;
  std::vector<double> block_range(kFirings / 4 * 16);
  for (double& r : block_range) r = 1.0 + 18.0 * u(rng) * u(rng);
  for (int f = 0; f < kFirings; ++f) {
    for (int ring = 0; ring < 16; ++ring) {
      if (u(rng) < 0.3) continue;
      const double base = block_range[static_cast<std::size_t>((f / 4) * 16 + ring / 2 * 2)];
      const double r = u(rng) < 0.2 ? 1.0 + 18.0 * u(rng) : base + 0.05 * (u(rng) - 0.5);
      pts.push_back(beam(r, ring, f, 0.0f));
    }
  }
  PrecipitationFilterConfig c;
  c.min_neighbours = 2;
  PrecipitationFilter f(c);
  std::vector<std::uint8_t> is_flake;
  const std::size_t n = f.classify(pts, is_flake);
  std::size_t expected = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const LidarPoint& p = pts[i];
    const double r = std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
    const int k = brute_force_neighbours(pts, i, f.search_radius(r));
    const bool want = r <= c.max_range && k < c.min_neighbours;
    ASSERT_EQ(is_flake[i] != 0, want) << "point " << i << " at " << r << " m, ring " << p.ring << ", " << k
                                      << " neighbours";
    expected += want;
  }
  EXPECT_EQ(n, expected);
  EXPECT_GT(n, 200u);
  EXPECT_LT(n, pts.size() / 2);
  std::vector<std::size_t> perm(pts.size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<LidarPoint> shuffled;
  for (std::size_t i : perm) shuffled.push_back(pts[i]);
  std::vector<std::uint8_t> is_flake2;
  EXPECT_EQ(f.classify(shuffled, is_flake2), n);
  for (std::size_t k = 0; k < perm.size(); ++k) ASSERT_EQ(is_flake2[k], is_flake[perm[k]]) << k;
}

TEST(PrecipitationFilter, ApplyKeepsOrderAndCompactsTheParallelIndex) {
  std::mt19937_64 rng(7);
  const Scan s = wall(10.0, 3.0, 20.0f, 0.05, rng);
  std::vector<LidarPoint> pts = s.points;
  std::vector<int> index(pts.size());
  for (std::size_t i = 0; i < index.size(); ++i) index[i] = static_cast<int>(i);
  PrecipitationFilter f{PrecipitationFilterConfig{}};
  const std::size_t removed = f.apply(pts, &index);
  EXPECT_GT(removed, 0u);
  ASSERT_EQ(pts.size(), s.points.size() - removed);
  ASSERT_EQ(index.size(), pts.size());
  for (std::size_t k = 0; k < index.size(); ++k) {
    if (k > 0) {
      EXPECT_LT(index[k - 1], index[k]);
    }
    const LidarPoint& o = s.points[static_cast<std::size_t>(index[k])];
    EXPECT_EQ(o.x, pts[k].x);
    EXPECT_EQ(o.time, pts[k].time);
    EXPECT_FALSE(s.flake[static_cast<std::size_t>(index[k])] && o.intensity > 2.0f);
  }
  std::vector<int> wrong(3, 0);
  EXPECT_THROW(f.apply(pts, &wrong), std::invalid_argument);
}

TEST(PrecipitationFilter, DisabledRemovesNothingAndTheOneShotFormAgrees) {
  std::vector<LidarPoint> pts{beam(2.0, 4, 10, 0.0f), beam(3.0, 9, 500, 1.0f)};
  PrecipitationFilterConfig c;
  c.enabled = false;
  std::vector<LidarPoint> copy = pts;
  EXPECT_EQ(remove_precipitation(copy, c), 0u);
  EXPECT_EQ(copy.size(), 2u);
  c.enabled = true;
  EXPECT_EQ(remove_precipitation(copy, c), 2u);
  EXPECT_TRUE(copy.empty());
  EXPECT_EQ(remove_precipitation(copy, c), 0u);  // empty input
}

TEST(PrecipitationFilter, NonFinitePointsAreNeitherFlakesNorNeighbours) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<LidarPoint> pts{beam(2.0, 5, 100, 0.0f), beam(2.0, 5, 101, 0.0f), beam(2.0, 5, 102, 0.0f)};
  LidarPoint bad = beam(2.0, 5, 103, 0.0f);
  bad.x = nan;
  pts.push_back(bad);
  LidarPoint dark_nan = beam(5.0, 8, 700, 0.0f);
  dark_nan.intensity = nan;  // no intensity: not a candidate
  pts.push_back(dark_nan);
  PrecipitationFilterConfig c;
  c.min_neighbours = 2;
  PrecipitationFilter f(c);
  std::vector<std::uint8_t> is_flake;
  EXPECT_EQ(f.classify(pts, is_flake), 0u);  // the three finite ones have two neighbours each
  c.min_neighbours = 3;                      // the NaN point does not make a third
  PrecipitationFilter g(c);
  EXPECT_EQ(g.classify(pts, is_flake), 3u);
  EXPECT_EQ(is_flake[3], 0);
  EXPECT_EQ(is_flake[4], 0);
  pts.push_back(beam(3.0, 0, 0, 0.0f));
  pts.back().ring = PrecipitationFilter::kMaxRings;
  EXPECT_THROW(g.classify(pts, is_flake), std::invalid_argument);
}

TEST(PrecipitationFilter, RejectsBadConfigurations) {
  auto bad = [](auto change) {
    PrecipitationFilterConfig c;
    change(c);
    EXPECT_THROW(PrecipitationFilter{c}, std::invalid_argument);
  };
  bad([](PrecipitationFilterConfig& c) { c.max_intensity = -1.0f; });
  bad([](PrecipitationFilterConfig& c) { c.max_intensity = std::numeric_limits<float>::quiet_NaN(); });
  bad([](PrecipitationFilterConfig& c) { c.max_range = 0.0; });
  bad([](PrecipitationFilterConfig& c) { c.radius_multiplier = -2.0; });
  bad([](PrecipitationFilterConfig& c) { c.azimuth_resolution = 0.0; });
  bad([](PrecipitationFilterConfig& c) { c.min_radius = std::numeric_limits<double>::infinity(); });
  bad([](PrecipitationFilterConfig& c) { c.min_neighbours = 0; });
  bad([](PrecipitationFilterConfig& c) { c.ring_spacing = -0.1; });
  try {
    PrecipitationFilterConfig c;
    c.min_neighbours = -4;
    PrecipitationFilter f(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_neighbours"), std::string::npos);
  }
}

}  // namespace
}  // namespace afrlio::fusion
