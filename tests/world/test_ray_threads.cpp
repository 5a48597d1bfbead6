// Thread safety and determinism: a large batch cast on several threads is bit-identical to the
// same batch cast on one, and concurrent cast() calls from several client threads are safe.
// Run under ThreadSanitizer too (label tsan; tests/world/CMakeLists.txt).
#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "sim/ray_bench.hpp"
#include "sim/world.hpp"
#include "world_fixtures.hpp"

namespace afrlio::sim {
namespace {

// Bitwise equality of every field (no tolerance: the same bits).
bool same_bits(const sensors::RayHit& a, const sensors::RayHit& b) {
  const auto eq = [](const auto& x, const auto& y) { return std::memcmp(&x, &y, sizeof(x)) == 0; };
  bool same = a.hit == b.hit && eq(a.range, b.range) && eq(a.body_id, b.body_id) &&
              a.dynamic == b.dynamic && eq(a.optical_depth, b.optical_depth) &&
              a.smoke_count == b.smoke_count &&
              eq(a.material.reflectivity, b.material.reflectivity) &&
              eq(a.material.rcs_per_m2, b.material.rcs_per_m2) &&
              a.material.specular == b.material.specular;
  for (int k = 0; k < 3; ++k)
    same = same && eq(a.point[k], b.point[k]) && eq(a.normal[k], b.normal[k]) &&
           eq(a.body_velocity[k], b.body_velocity[k]);
  for (int k = 0; k < a.smoke_count && same; ++k)
    same = eq(a.smoke[k].r_in, b.smoke[k].r_in) && eq(a.smoke[k].r_out, b.smoke[k].r_out) &&
           eq(a.smoke[k].extinction, b.smoke[k].extinction);
  return same;
}

std::vector<sensors::Ray> big_batch() {
  // VLP-16 scans from poses through the mixed world (actors, smoke, tunnel), plus random rays
  // with random times so that actors are seen at many instants.
  std::vector<sensors::Ray> rays, scan;
  for (int k = 0; k < 6; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(-20.0 + 25.0 * k, 1.0, 0.9);
    vlp16_scan(T, 2.0 + k, 10.0, 100.0, 1800, scan);
    rays.insert(rays.end(), scan.begin(), scan.end());
  }
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-60.0, 140.0), z(0.2, 8.0), t(0.0, 40.0);
  std::normal_distribution<double> g;
  for (int i = 0; i < 60000; ++i)
    rays.push_back(
        testing::make_ray({u(rng), 0.2 * u(rng), z(rng)}, {g(rng), g(rng), g(rng)}, 150.0, t(rng)));
  return rays;
}

TEST(RayThreads, MultiThreadedIsBitIdenticalToSingleThreaded) {
  const WorldConfig w = testing::mixed_world();
  const World serial(w, WorldOptions{1});
  const World parallel(w, WorldOptions{2, 256});
  const World many(w, WorldOptions{5, 97});  // more threads than cores, odd chunks
  ASSERT_EQ(parallel.threads(), 2);
  const auto rays = big_batch();
  ASSERT_GT(rays.size(), 200000u);
  std::vector<sensors::RayHit> a(rays.size()), b(rays.size()), c(rays.size());
  serial.cast(rays, a);
  parallel.cast(rays, b);
  many.cast(rays, c);
  std::size_t differ_b = 0, differ_c = 0, hits = 0, dynamic = 0, smoky = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    differ_b += same_bits(a[i], b[i]) ? 0 : 1;
    differ_c += same_bits(a[i], c[i]) ? 0 : 1;
    hits += a[i].hit ? 1 : 0;
    dynamic += a[i].dynamic ? 1 : 0;
    smoky += a[i].smoke_count > 0 ? 1 : 0;
  }
  EXPECT_EQ(differ_b, 0u);
  EXPECT_EQ(differ_c, 0u);
  // The batch exercises everything.
  EXPECT_GT(hits, rays.size() / 2);
  EXPECT_GT(dynamic, 100u);
  EXPECT_GT(smoky, 1000u);
}

TEST(RayThreads, ConcurrentClientsGetTheSameAnswers) {
  const WorldConfig w = testing::mixed_world();
  const World world(w, WorldOptions{2, 128});
  const auto rays = big_batch();
  std::vector<sensors::RayHit> expected(rays.size());
  world.cast_serial(rays, expected);
  // Three client threads: two large batches (through the pool) and one of small batches (on
  // the client's own thread), all at once.
  std::vector<sensors::RayHit> r1(rays.size()), r2(rays.size()), r3(rays.size());
  std::thread t1([&] { world.cast(rays, r1); });
  std::thread t2([&] { world.cast(rays, r2); });
  std::thread t3([&] {
    for (std::size_t begin = 0; begin < rays.size(); begin += 100) {
      const std::size_t n = std::min<std::size_t>(100, rays.size() - begin);
      world.cast(std::span(rays).subspan(begin, n), std::span(r3).subspan(begin, n));
    }
  });
  t1.join();
  t2.join();
  t3.join();
  std::size_t differ = 0;
  for (std::size_t i = 0; i < rays.size(); ++i)
    differ += (same_bits(expected[i], r1[i]) && same_bits(expected[i], r2[i]) &&
               same_bits(expected[i], r3[i]))
                  ? 0
                  : 1;
  EXPECT_EQ(differ, 0u);
}

}  // namespace
}  // namespace afrlio::sim
