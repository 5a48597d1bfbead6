// Smoke: exact optical depth along rays, the time window with its fades, and the segments.
#include <cmath>

#include <gtest/gtest.h>

#include "sim/smoke.hpp"
#include "sim/world.hpp"
#include "world_fixtures.hpp"

namespace afrlio::sim {
namespace {

using testing::make_ray;

SmokeConfig cloud(double ext) {
  SmokeConfig s;
  s.center = {20.0, 0.0, 3.0};
  s.size = {10.0, 8.0, 6.0};
  s.extinction = ext;
  s.start = 10.0;
  s.end = 30.0;
  s.fade = 4.0;
  return s;
}

TEST(Smoke, FadeInHoldFadeOut) {
  const SmokeVolume v(cloud(0.4));
  EXPECT_EQ(v.extinction_at(9.99), 0.0);
  EXPECT_NEAR(v.extinction_at(11.0), 0.1, 1e-15);
  EXPECT_NEAR(v.extinction_at(12.0), 0.2, 1e-15);
  EXPECT_EQ(v.extinction_at(20.0), 0.4);
  EXPECT_NEAR(v.extinction_at(29.0), 0.1, 1e-15);
  EXPECT_EQ(v.extinction_at(30.5), 0.0);
  SmokeConfig always = cloud(0.4);
  always.start.reset();
  always.end.reset();
  EXPECT_EQ(SmokeVolume(always).extinction_at(-1e6), 0.4);
  SmokeConfig short_window = cloud(0.4);
  short_window.end = 14.0;  // shorter than both fades: the ramps meet at 12 s
  EXPECT_NEAR(SmokeVolume(short_window).fade_at(12.0), 0.5, 1e-15);
}

// Midpoint-rule integral of the extinction along the ray (an independent oracle).
double integrate(const World& world, const sensors::Ray& ray, double range) {
  const int n = 400000;
  const double dr = range / n;
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
    sum += world.smoke_extinction(ray.origin + (i + 0.5) * dr * ray.direction, ray.t) * dr;
  return sum;
}

TEST(Smoke, OpticalDepthIsExactAlongRays) {
  WorldConfig w;
  w.smoke.push_back(cloud(0.4));
  const World world(w, WorldOptions{1});
  auto h = world.cast_one(make_ray({0.0, 0.0, 3.0}, {1, 0, 0}, 100.0, 20.0));
  EXPECT_FALSE(h.hit);
  EXPECT_NEAR(h.optical_depth, 0.4 * 10.0, 1e-12);
  ASSERT_EQ(h.smoke_count, 1);
  EXPECT_FLOAT_EQ(h.smoke[0].r_in, 15.0f);
  EXPECT_FLOAT_EQ(h.smoke[0].r_out, 25.0f);
  EXPECT_FLOAT_EQ(h.smoke[0].extinction, 0.4f);
  // Oblique rays at several times, against numerical integration.
  for (const double t : {11.0, 20.0, 28.5}) {
    const auto ray = make_ray({0.0, -2.0, 0.5}, {1.0, 0.15, 0.12}, 60.0, t);
    h = world.cast_one(ray);
    EXPECT_NEAR(h.optical_depth, integrate(world, ray, 60.0), 1e-3) << t;
    EXPECT_GT(h.optical_depth, 0.0);
  }
  // Outside the window there is no smoke at all.
  h = world.cast_one(make_ray({0.0, 0.0, 3.0}, {1, 0, 0}, 100.0, 35.0));
  EXPECT_EQ(h.optical_depth, 0.0);
  EXPECT_EQ(h.smoke_count, 0);
  // From inside the cloud, the segment starts at the origin.
  h = world.cast_one(make_ray({20.0, 0.0, 3.0}, {0, 1, 0}, 100.0, 20.0));
  EXPECT_NEAR(h.optical_depth, 0.4 * 4.0, 1e-12);
  EXPECT_EQ(h.smoke[0].r_in, 0.0f);
}

TEST(Smoke, DepthStopsAtTheHit) {
  WorldConfig w;
  w.smoke.push_back(cloud(0.4));
  BoxConfig wall;
  wall.center = {20.0, 0.0, 3.0};
  wall.size = {1.0, 20.0, 6.0};
  w.boxes.push_back(wall);
  const World world(w, WorldOptions{1});
  const auto h = world.cast_one(make_ray({0.0, 0.0, 3.0}, {1, 0, 0}, 100.0, 20.0));
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.range, 19.5, 1e-9);
  EXPECT_NEAR(h.optical_depth, 0.4 * 4.5, 1e-9);
  ASSERT_EQ(h.smoke_count, 1);
  EXPECT_FLOAT_EQ(h.smoke[0].r_out, 19.5f);
}

TEST(Smoke, ManyVolumesAddUpAndTheNearestSegmentsAreKeptInOrder) {
  WorldConfig w;
  double expected = 0.0;
  for (int k = 5; k >= 0; --k) {  // added far to near, to exercise the sorting
    SmokeConfig s;
    s.center = {10.0 * k + 5.0, 0.0, 1.0};
    s.size = {4.0, 4.0, 4.0};
    s.extinction = 0.1 * (k + 1);
    w.smoke.push_back(s);
    expected += 0.1 * (k + 1) * 4.0;
  }
  const World world(w, WorldOptions{1});
  const auto h = world.cast_one(make_ray({0.0, 0.0, 1.0}, {1, 0, 0}, 100.0, 0.0));
  EXPECT_NEAR(h.optical_depth, expected, 1e-12);
  ASSERT_EQ(h.smoke_count, sensors::RayHit::kMaxSmokeSegments);
  for (int k = 0; k < h.smoke_count; ++k) {
    EXPECT_FLOAT_EQ(h.smoke[k].r_in, 10.0f * k + 3.0f);
    EXPECT_FLOAT_EQ(h.smoke[k].extinction, 0.1f * (k + 1));
  }
}

}  // namespace
}  // namespace afrlio::sim
