// Hits on analytic shapes are exact: every range within 1 mm of the exact distance (issue 3; in
// practice within 1e-9 m), with the right normal. Each oracle is independent of the engine: rays
// are aimed from outside a convex solid at a chosen point of its surface, so that point is the
// first hit.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "sim/mesh.hpp"
#include "sim/world.hpp"
#include "world_fixtures.hpp"

namespace afrlio::sim {
namespace {

using testing::make_ray;

// For the test report (ctest --output-junit / --gtest_output=xml): the largest error found.
std::string sci(double v) {
  std::ostringstream os;
  os << std::scientific << std::setprecision(2) << v;
  return os.str();
}

constexpr double kTolerance = 1e-3;  // the floor
constexpr double kExpected = 1e-7;   // what double-precision refinement achieves

// A random unit vector in the hemisphere around n, at least `min_cos` from grazing.
Eigen::Vector3d random_outward(std::mt19937_64& rng, const Eigen::Vector3d& n, double min_cos) {
  std::normal_distribution<double> g;
  for (;;) {
    const Eigen::Vector3d d = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    if (d.dot(n) > min_cos) return d;
  }
}

TEST(RayAccuracy, GroundPlane) {
  WorldConfig w;
  w.ground.size = {400.0, 400.0};
  const World world(w, WorldOptions{1});
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-100.0, 100.0), h(0.2, 30.0);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d target(u(rng), u(rng), 0.0);
    const Eigen::Vector3d origin =
        target + random_outward(rng, Eigen::Vector3d::UnitZ(), 0.02) * h(rng) * 3.0;
    if (origin.head<2>().cwiseAbs().maxCoeff() > 199.0) continue;
    const double expected = (origin - target).norm();
    const auto hit = world.cast_one(make_ray(origin, target - origin, 1000.0));
    ASSERT_TRUE(hit.hit);
    worst = std::max(worst, std::abs(hit.range - expected));
    ASSERT_NEAR(hit.normal.z(), 1.0, 1e-12);
    ASSERT_EQ(hit.body_id, 0);
  }
  EXPECT_LT(worst, kExpected);
  RecordProperty("ground_max_error_m", sci(worst));
}

TEST(RayAccuracy, YawedBoxesExactDespiteCollisionMargins) {
  WorldConfig w;
  BoxConfig b;
  b.center = {30.0, -12.0, 6.0};
  b.size = {4.0, 2.5, 3.0};
  b.yaw_deg = 33.0;
  w.boxes.push_back(b);
  const World world(w, WorldOptions{1});
  const Eigen::Isometry3d T = yaw_pose(b.center, b.yaw_deg);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0), dist(0.5, 80.0);
  std::uniform_int_distribution<int> face(0, 5);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const int f = face(rng), axis = f / 2;
    const double sign = f % 2 ? 1.0 : -1.0;
    Eigen::Vector3d p_local(u(rng) * 0.5 * b.size.x(), u(rng) * 0.5 * b.size.y(),
                            u(rng) * 0.5 * b.size.z());
    p_local[axis] = sign * 0.5 * b.size[axis];
    Eigen::Vector3d n_local = Eigen::Vector3d::Zero();
    n_local[axis] = sign;
    const Eigen::Vector3d target = T * p_local, n = T.linear() * n_local;
    const Eigen::Vector3d origin = target + random_outward(rng, n, 0.05) * dist(rng);
    if (origin.z() < 0.05) continue;  // keep the ground out of the way
    const auto hit = world.cast_one(make_ray(origin, target - origin, 100.0));
    ASSERT_TRUE(hit.hit);
    ASSERT_EQ(hit.body_id, 1);
    worst = std::max(worst, std::abs(hit.range - (origin - target).norm()));
    ASSERT_NEAR((hit.normal - n).norm(), 0.0, 1e-9);
  }
  EXPECT_LT(worst, kExpected);
  EXPECT_LT(worst, kTolerance);
  RecordProperty("box_max_error_m", sci(worst));
}

TEST(RayAccuracy, CylindersAnalytic) {
  CylinderConfig thin;
  thin.center = {-8.0, 15.0, 3.0};
  thin.radius = 0.35;
  thin.height = 6.0;
  CylinderConfig thick = thin;
  thick.center = {20.0, 20.0, 2.0};
  thick.radius = 2.5;
  thick.height = 4.0;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0), dist(0.3, 60.0);
  for (const auto& cyl : {thin, thick}) {
    WorldConfig w;
    w.cylinders.push_back(cyl);
    const World world(w, WorldOptions{1});
    double worst = 0.0, worst_normal = 0.0;
    int n_cap = 0;
    const Eigen::Vector3d base = cyl.center - Eigen::Vector3d(0, 0, 0.5 * cyl.height);
    for (int i = 0; i < 10000; ++i) {
      Eigen::Vector3d target, n;
      if (unit(rng) < 0.8) {  // side
        const double a = 2.0 * std::numbers::pi * unit(rng);
        n = Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
        target = base + cyl.radius * n + Eigen::Vector3d(0, 0, cyl.height * unit(rng));
      } else {  // top cap
        const double a = 2.0 * std::numbers::pi * unit(rng), r = cyl.radius * std::sqrt(unit(rng));
        n = Eigen::Vector3d::UnitZ();
        target = base + Eigen::Vector3d(r * std::cos(a), r * std::sin(a), cyl.height);
        ++n_cap;
      }
      const Eigen::Vector3d origin = target + random_outward(rng, n, 0.05) * dist(rng);
      if (origin.z() < 0.05) continue;
      const auto hit = world.cast_one(make_ray(origin, target - origin, 100.0));
      ASSERT_TRUE(hit.hit) << i;
      ASSERT_EQ(hit.body_id, 1);
      worst = std::max(worst, std::abs(hit.range - (origin - target).norm()));
      worst_normal = std::max(worst_normal, (hit.normal - n).norm());
    }
    EXPECT_GT(n_cap, 1000);
    EXPECT_LT(worst, kExpected) << cyl.radius;
    RecordProperty("cylinder_r" + std::to_string(cyl.radius) + "_max_error_m", sci(worst));
    EXPECT_LT(worst_normal, 1e-6) << cyl.radius;  // the analytic normal, not a facet's
  }
}

TEST(RayAccuracy, CylinderSilhouetteIsTheCircleNotThePrism) {
  // Rays passing 0.5 mm outside the radius miss; 0.5 mm inside, they hit: the cylinder is
  // intersected analytically, not as the 24-sided prism it is drawn as.
  WorldConfig w;
  CylinderConfig c;
  c.center = {0.0, 10.0, 2.0};
  c.radius = 1.0;
  c.height = 4.0;
  w.cylinders.push_back(c);
  const World world(w, WorldOptions{1});
  for (int k = 0; k < 48; ++k) {
    const double a = 2.0 * std::numbers::pi * (k + 0.5) / 48.0;  // through vertices and edges
    const Eigen::Vector2d radial(std::cos(a), std::sin(a)), tangent(-radial.y(), radial.x());
    for (const double offset : {0.9995, 1.0005}) {
      const Eigen::Vector2d p = Eigen::Vector2d(0.0, 10.0) + offset * radial - 20.0 * tangent;
      const auto hit =
          world.cast_one(make_ray({p.x(), p.y(), 2.0}, {tangent.x(), tangent.y(), 0.0}, 40.0));
      EXPECT_EQ(hit.hit, offset < 1.0) << a << " " << offset;
    }
  }
}

TEST(RayAccuracy, TunnelWalls) {
  WorldConfig w;
  w.ground.size = {400.0, 400.0};
  TunnelConfig t;
  t.from = {10.0, -5.0};
  t.to = {150.0, 40.0};
  t.width = 9.0;
  t.height = 5.5;
  w.tunnels.push_back(t);
  const World world(w, WorldOptions{1});
  const Eigen::Vector2d axis = (t.to - t.from).normalized(), lateral(-axis.y(), axis.x());
  const double length = (t.to - t.from).norm();
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> g;
  double worst = 0.0;
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    // Origin inside, in tunnel coordinates (s along, y lateral, z up).
    const double s0 = 20.0 + (length - 40.0) * unit(rng);
    const double y0 = (unit(rng) - 0.5) * 8.0, z0 = 0.2 + 5.0 * unit(rng);
    const Eigen::Vector3d d_t = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    // The first of the planes y = +-w/2, z = h, z = 0 that the ray reaches (all within reach of
    // the portals, else skip).
    double expected = 1e9;
    if (d_t.y() != 0.0) expected = std::min(expected, ((d_t.y() > 0 ? 4.5 : -4.5) - y0) / d_t.y());
    if (d_t.z() > 0.0) expected = std::min(expected, (5.5 - z0) / d_t.z());
    if (d_t.z() < 0.0) expected = std::min(expected, -z0 / d_t.z());
    const double s_hit = s0 + expected * d_t.x();
    if (s_hit < 0.5 || s_hit > length - 0.5) continue;
    const Eigen::Vector2d o2 = t.from + s0 * axis + y0 * lateral;
    const Eigen::Vector2d d2 = d_t.x() * axis + d_t.y() * lateral;
    const auto hit =
        world.cast_one(make_ray({o2.x(), o2.y(), z0}, {d2.x(), d2.y(), d_t.z()}, 200.0));
    ASSERT_TRUE(hit.hit);
    worst = std::max(worst, std::abs(hit.range - expected));
    ++checked;
  }
  EXPECT_GT(checked, 15000);
  EXPECT_LT(worst, kExpected);
  RecordProperty("tunnel_max_error_m", sci(worst));
}

TEST(RayAccuracy, LongSkyRaysForGnss) {
  // 1000 m rays toward the sky from the ground: open sky misses, a roof blocks.
  WorldConfig w;
  BoxConfig roof;
  roof.center = {0.0, 0.0, 10.0};
  roof.size = {20.0, 20.0, 0.5};
  w.boxes.push_back(roof);
  const World world(w, WorldOptions{1});
  auto h = world.cast_one(make_ray({30.0, 0.0, 1.0}, {0.1, 0.2, 1.0}, 1000.0));
  EXPECT_FALSE(h.hit);
  h = world.cast_one(make_ray({0.0, 0.0, 1.0}, {0.05, 0.02, 1.0}, 1000.0));
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.point.z(), 9.75, 1e-9);
  // A low satellite (5 deg elevation) seen past the roof's edge at 500 m: still a miss.
  const double el = 5.0 * std::numbers::pi / 180.0;
  h = world.cast_one(make_ray({0.0, 30.0, 1.0}, {0.0, std::cos(el), std::sin(el)}, 1000.0));
  EXPECT_FALSE(h.hit);
}

}  // namespace
}  // namespace afrlio::sim
