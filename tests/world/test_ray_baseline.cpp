// The engine against the naive Bullet baseline (every object its own collision object): the same
// answers except for the baseline's known errors (collision margins), and the interface checks.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "sim/mesh.hpp"
#include "sim/naive_bullet_caster.hpp"
#include "sim/ray_bench.hpp"
#include "sim/scene.hpp"
#include "sim/shapes.hpp"
#include "sim/world.hpp"
#include "world_fixtures.hpp"

namespace afrlio::sim {
namespace {

using testing::make_ray;

std::vector<sensors::Ray> scans_through(const WorldConfig&, int n_poses) {
  std::vector<sensors::Ray> all, scan;
  for (int k = 0; k < n_poses; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(-40.0 + 170.0 * k / (n_poses - 1), 0.05 * k, 0.8);
    T.linear() = Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    vlp16_scan(T, 3.0 + 0.5 * k, 10.0, 100.0, 900, scan);
    all.insert(all.end(), scan.begin(), scan.end());
  }
  return all;
}

// True when the exact solid(s) of `body` (boxes, cylinders or an actor at time t) are crossed
// by the ray before range r_max: an oracle independent of both casters.
bool exact_solid_hit_before(const Scene& scene, const World& world, std::int32_t body,
                            const sensors::Ray& ray, double r_max) {
  double r = 0.0;
  Eigen::Vector3d n;
  for (const auto& b : scene.boxes) {
    if (b.body_id != body) continue;
    const Eigen::Vector3d o = b.T_world_box.inverse() * ray.origin;
    const Eigen::Vector3d d = b.T_world_box.linear().transpose() * ray.direction;
    if (intersect_box(o, d, -b.half_extents, b.half_extents, 1e-6, r_max - 1e-6, r, n)) return true;
  }
  for (const auto& c : scene.cylinders)
    if (c.body_id == body && intersect_cylinder(ray.origin - c.base, ray.direction, c.radius,
                                                c.height, 1e-6, r_max - 1e-6, r, n))
      return true;
  if (body >= scene.first_actor_id) {
    const Actor& a = world.actors()[body - scene.first_actor_id];
    return a.intersect(a.at(ray.t), ray.origin, ray.direction, 1e-6, r_max - 1e-6, r, n);
  }
  return false;
}

bool is_convex_solid(const Scene& scene, std::int32_t body) {
  const auto kind = scene.bodies[body].kind;
  return kind == BodyKind::kBox || kind == BodyKind::kCylinder || kind == BodyKind::kActor ||
         kind == BodyKind::kTunnel;  // a tunnel's pillars are boxes
}

TEST(RayBaseline, EngineAgreesWithNaiveBulletOnAMixedWorld) {
  const WorldConfig w = testing::mixed_world();
  const World world(w);
  const NaiveBulletCaster naive(w);
  const Scene scene = build_scene(w);
  // Ground, boxes, 10 pillars, a cylinder, 2 meshes, the tunnel's shell and road, 2 actors.
  EXPECT_EQ(naive.object_count(), 1 + w.boxes.size() + 10 + 1 + 2 + 2 + 2);
  const auto rays = scans_through(w, 12);
  std::vector<sensors::RayHit> a(rays.size()), b(rays.size());
  world.cast(rays, a);
  naive.cast(rays, b);
  const HitComparison cmp = compare_hits(a, b, 0.05);
  EXPECT_GT(cmp.both_hit, rays.size() / 2);
  EXPECT_LT(static_cast<double>(cmp.mismatched), 3e-3 * static_cast<double>(rays.size()));
  // Every disagreement where the baseline reports a closer hit is on a convex Bullet shape
  // (btBoxShape, btCylinderShapeZ: margins and the approximate sub-simplex cast) and is the
  // baseline's error: the exact solid is not crossed before the engine's hit.
  std::size_t baseline_closer = 0, engine_closer = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const bool mismatch = a[i].hit != b[i].hit || std::abs(a[i].range - b[i].range) > 0.05;
    if (!mismatch) continue;
    if (b[i].hit && b[i].range < a[i].range) {
      ++baseline_closer;
      ASSERT_TRUE(is_convex_solid(scene, b[i].body_id)) << scene.bodies[b[i].body_id].name;
      EXPECT_FALSE(exact_solid_hit_before(scene, world, b[i].body_id, rays[i], a[i].range))
          << "ray " << i << " body " << scene.bodies[b[i].body_id].name;
    } else {
      ++engine_closer;
    }
  }
  EXPECT_GT(baseline_closer, 0u);  // the baseline's known errors do show
  EXPECT_LT(static_cast<double>(engine_closer), 5e-4 * static_cast<double>(rays.size()));
  std::size_t same_body = 0, dynamic = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (!(a[i].hit && b[i].hit) || std::abs(a[i].range - b[i].range) > 0.05) continue;
    // Where a tunnel's road lies on the ground the surfaces coincide: the engine answers the
    // ground (the lower body id), the baseline either.
    const bool road = std::abs(a[i].point.z()) < 1e-9 && a[i].body_id == 0 &&
                      scene.bodies[b[i].body_id].kind == BodyKind::kTunnel;
    same_body += a[i].body_id == b[i].body_id || road ? 1 : 0;
    dynamic += a[i].dynamic ? 1 : 0;
    EXPECT_NEAR(a[i].optical_depth, b[i].optical_depth, 0.05 * 0.2 + 1e-9);
  }
  EXPECT_GT(static_cast<double>(same_body), 0.999 * static_cast<double>(cmp.both_hit));
  EXPECT_GT(dynamic, 50u);  // the actors are seen
}

TEST(RayBaseline, BulletConvexShapesAreOffTheSurfaceTheEngineIsNot) {
  // Rays from all around at a yawed box: Bullet's btBoxShape answers (default margin, sub-simplex
  // convex cast) land centimetres off the true surface for a few per cent of rays (more near
  // edges); the engine's hits are on the surface to 1e-9 m for every ray.
  WorldConfig w;
  BoxConfig b;
  b.center = {-40.0, -12.0, 2.5};
  b.size = {4.6, 3.0, 5.0};
  b.yaw_deg = 14.0;
  w.boxes.push_back(b);
  const World world(w, WorldOptions{1});
  const NaiveBulletCaster naive(w);
  const Eigen::Isometry3d T = yaw_pose(b.center, b.yaw_deg);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  std::vector<sensors::Ray> rays;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d o(-40.0 + 10.0 * g(rng), 10.0 * g(rng), 0.8 + std::abs(g(rng)));
    const Eigen::Vector3d target = b.center + 2.0 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    rays.push_back(make_ray(o, target - o));
  }
  std::vector<sensors::RayHit> a(rays.size()), bh(rays.size());
  world.cast(rays, a);
  naive.cast(rays, bh);
  const auto off_surface = [&](const sensors::RayHit& h) {
    const Eigen::Vector3d p = T.inverse() * h.point;
    return (p.cwiseAbs() - 0.5 * b.size).maxCoeff();  // 0 on the surface, > 0 outside
  };
  int engine_box = 0, baseline_off = 0;
  double engine_worst = 0.0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (a[i].hit && a[i].body_id == 1) {
      ++engine_box;
      engine_worst = std::max(engine_worst, std::abs(off_surface(a[i])));
    }
    if (bh[i].hit && bh[i].body_id == 1 && std::abs(off_surface(bh[i])) > 0.005) ++baseline_off;
  }
  EXPECT_GT(engine_box, 2000);
  EXPECT_LT(engine_worst, 1e-9);
  EXPECT_GT(baseline_off, 20);
}

TEST(RayInterface, MalformedRaysAndSizeMismatchThrow) {
  const World world(WorldConfig{}, WorldOptions{2});
  std::vector<sensors::Ray> rays(3);
  std::vector<sensors::RayHit> hits(2);
  EXPECT_THROW(world.cast(rays, hits), std::invalid_argument);
  hits.resize(3);
  rays[1].direction = {1.0, 1.0, 0.0};
  try {
    world.cast(rays, hits);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rays[1] is malformed"), std::string::npos);
  }
  rays[1].direction = {0.0, 0.0, -1.0};
  rays[2].max_range = 0.0;
  EXPECT_THROW(world.cast(rays, hits), std::invalid_argument);
  rays[2].max_range = 5.0;
  rays[2].origin.x() = std::nan("");
  EXPECT_THROW(world.cast(rays, hits), std::invalid_argument);
  rays[2].origin.x() = 0.0;
  EXPECT_NO_THROW(world.cast(rays, hits));
  EXPECT_FALSE(hits[0].hit);        // +x from the origin, along the ground
  EXPECT_EQ(hits[0].range, 100.0);  // max_range when nothing is hit
  // Straight down from z = 0: the ground's top face at r = 0 is skipped (a ray may start on a
  // surface), the underside of the 0.1 m slab is hit.
  EXPECT_TRUE(hits[1].hit);
  EXPECT_NEAR(hits[1].range, 0.1, 1e-12);
  world.cast(std::span<const sensors::Ray>(), std::span<sensors::RayHit>());  // empty is fine

  // In a batch split over threads, the first malformed ray is the one reported.
  const World threaded(WorldConfig{}, WorldOptions{2, 256});
  std::vector<sensors::Ray> many(5000);
  std::vector<sensors::RayHit> many_hits(many.size());
  many[4000].max_range = -1.0;
  many[3000].direction = {0.0, 0.0, 0.0};
  try {
    threaded.cast(many, many_hits);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("rays[3000] is malformed", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace afrlio::sim
