// Tunnels: walls and ceiling where the config puts them, open portals, features, overlap test.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "sim/tunnel.hpp"
#include "sim/world.hpp"
#include "world_fixtures.hpp"

namespace afrlio::sim {
namespace {

using testing::make_ray;

WorldConfig tunnel_world(TunnelFeature feature) {
  WorldConfig w;
  w.ground.size = {400.0, 100.0};
  TunnelConfig t;
  t.from = {0.0, 0.0};
  t.to = {100.0, 0.0};
  t.width = 10.0;
  t.height = 6.0;
  t.feature = feature;
  t.feature_spacing = 20.0;
  w.tunnels.push_back(t);
  return w;
}

TEST(Tunnel, PlainTunnelWallsCeilingAndOpenPortals) {
  const World world(tunnel_world(TunnelFeature::kNone), WorldOptions{1});
  const Eigen::Vector3d inside(37.3, 1.0, 1.5);
  auto h = world.cast_one(make_ray(inside, {0, 1, 0}));
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.range, 4.0, 1e-9);
  EXPECT_EQ(h.body_id, 1);
  EXPECT_TRUE(h.material.specular);
  EXPECT_NEAR(h.normal.y(), -1.0, 1e-12);
  h = world.cast_one(make_ray(inside, {0, -1, 0}));
  EXPECT_NEAR(h.range, 6.0, 1e-9);
  h = world.cast_one(make_ray(inside, {0, 0, 1}));
  EXPECT_NEAR(h.range, 4.5, 1e-9);
  // Along the axis the ray leaves through the portal: nothing but sky (max range 1000 m).
  h = world.cast_one(make_ray(inside, {1, 0, 0}, 1000.0));
  EXPECT_FALSE(h.hit);
  EXPECT_EQ(h.range, 1000.0);
  // The floor inside a tunnel on the ground is the ground.
  h = world.cast_one(make_ray(inside, {0.3, 0.1, -1}));
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.body_id, 0);
  EXPECT_NEAR(h.point.z(), 0.0, 1e-12);
  // From outside, the outer wall (0.5 m thick) and the roof.
  h = world.cast_one(make_ray({50.0, 20.0, 2.0}, {0, -1, 0}));
  EXPECT_NEAR(h.range, 20.0 - 5.5, 1e-9);
  h = world.cast_one(make_ray({50.0, 0.0, 50.0}, {0, 0, -1}));
  EXPECT_NEAR(h.range, 50.0 - 6.5, 1e-9);
  // A portal face: the cross-section of the left wall.
  h = world.cast_one(make_ray({-10.0, 5.2, 2.0}, {1, 0, 0}));
  EXPECT_NEAR(h.range, 10.0, 1e-9);
  EXPECT_NEAR(h.normal.x(), -1.0, 1e-12);
}

TEST(Tunnel, FloorExistsBeyondTheGround) {
  auto w = tunnel_world(TunnelFeature::kNone);
  w.ground.size = {20.0, 20.0};  // covers only x in [-10, 10]
  const World world(w, WorldOptions{1});
  const auto h = world.cast_one(make_ray({60.0, 0.0, 1.0}, {0, 0, -1}));
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.range, 1.0, 1e-12);
  EXPECT_EQ(h.body_id, 1);
  EXPECT_FLOAT_EQ(h.material.reflectivity, static_cast<float>(w.ground.material.reflectivity));
}

TEST(Tunnel, PillarsNichesAndLampsEverySpacing) {
  // Sideways rays every 0.5 m along the tunnel at 1.5 m height: the wall distance changes exactly
  // where the features are (first at spacing / 2 = 10 m, then every 20 m).
  for (const auto feature : {TunnelFeature::kPillars, TunnelFeature::kNiches}) {
    const World world(tunnel_world(feature), WorldOptions{1});
    int near = 0, far = 0, plain = 0;
    for (double x = 0.25; x < 100.0; x += 0.5) {
      const auto h = world.cast_one(make_ray({x, 0.0, 1.5}, {0, 1, 0}));
      ASSERT_TRUE(h.hit);
      const double phase = std::fmod(x - 10.0 + 100.0, 20.0);
      const double dist_to_feature = std::min(phase, 20.0 - phase);
      if (std::abs(h.range - 5.0) < 1e-9) {
        ++plain;
        EXPECT_GT(dist_to_feature, feature == TunnelFeature::kPillars ? 0.29 : 0.99) << x;
      } else if (std::abs(h.range - (5.0 - kPillarDepth)) < 1e-9) {
        ++near;
        EXPECT_LT(dist_to_feature, 0.3) << x;
      } else if (std::abs(h.range - (5.0 + kNicheDepthFraction * 0.5)) < 1e-9) {
        ++far;
        EXPECT_LT(dist_to_feature, 1.0) << x;
      } else {
        ADD_FAILURE() << "unexpected range " << h.range << " at x = " << x;
      }
    }
    if (feature == TunnelFeature::kPillars) {
      EXPECT_EQ(near, 5 * 2);  // 0.6 m pillars at 10, 30, ..., 90 m: two samples each
      EXPECT_EQ(far, 0);
    } else {
      EXPECT_EQ(far, 5 * 4);  // 2 m niches: four samples each
      EXPECT_EQ(near, 0);
    }
    EXPECT_GT(plain, 150);
  }
  const World lamps(tunnel_world(TunnelFeature::kLamps), WorldOptions{1});
  auto h = lamps.cast_one(make_ray({30.0, 0.0, 1.0}, {0, 0, 1}));
  EXPECT_NEAR(h.range, 5.0 - kLampHeight, 1e-9);
  EXPECT_FLOAT_EQ(h.material.reflectivity, static_cast<float>(kLampMaterial.reflectivity));
  h = lamps.cast_one(make_ray({20.0, 0.0, 1.0}, {0, 0, 1}));
  EXPECT_NEAR(h.range, 5.0, 1e-9);
}

TEST(Tunnel, DiagonalTunnelWallDistance) {
  WorldConfig w;
  TunnelConfig t;
  t.from = {10.0, 10.0};
  t.to = {70.0, 70.0};
  t.width = 8.0;
  t.height = 5.0;
  w.tunnels.push_back(t);
  const World world(w, WorldOptions{1});
  // From the axis, at 40 degrees off the wall direction, the inner wall is 4 / sin(40 deg) away.
  const double a = std::numbers::pi / 4.0 + 40.0 * std::numbers::pi / 180.0;
  const auto h = world.cast_one(make_ray({40.0, 40.0, 2.0}, {std::cos(a), std::sin(a), 0.0}));
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.range, 4.0 / std::sin(40.0 * std::numbers::pi / 180.0), 1e-9);
}

TEST(Tunnel, FootprintOverlap) {
  TunnelConfig a;
  a.from = {0.0, 0.0};
  a.to = {50.0, 0.0};
  TunnelConfig b = a;
  b.from = {50.0, 0.0};  // end to end: touching, not overlapping
  b.to = {90.0, 0.0};
  EXPECT_FALSE(footprints_overlap(tunnel_footprint(a), tunnel_footprint(b)));
  b.from = {49.0, 0.0};
  EXPECT_TRUE(footprints_overlap(tunnel_footprint(a), tunnel_footprint(b)));
  b.from = {20.0, 11.0};  // side by side, outer walls 11 m apart centre to centre: touching
  b.to = {60.0, 11.0};
  EXPECT_FALSE(footprints_overlap(tunnel_footprint(a), tunnel_footprint(b)));
  b.from = {25.0, -30.0};  // crossing
  b.to = {25.0, 30.0};
  EXPECT_TRUE(footprints_overlap(tunnel_footprint(a), tunnel_footprint(b)));
}

}  // namespace
}  // namespace afrlio::sim
