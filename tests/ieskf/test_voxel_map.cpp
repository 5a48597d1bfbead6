// The incremental voxel map: downsampling, exact kNN against brute force, deletion outside the
// local region, bounded memory over a 1 km drive.
#include <algorithm>
#include <limits>
#include <map>
#include <cmath>
#include <random>
#include <set>
#include <span>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "fusion/voxel_map.hpp"
#include "sensors/rng.hpp"
#include "synthetic_scene.hpp"

namespace afrlio::fusion {
namespace {

std::vector<Eigen::Vector3d> random_points(sensors::Rng& rng, int n, double extent) {
  std::uniform_real_distribution<double> u(-extent, extent);
  std::vector<Eigen::Vector3d> out(n);
  for (auto& p : out) p = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return out;
}

// The 16 smallest squared distances from q to pts, ascending (float, as the map stores).
std::vector<float> brute_nearest16(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& q) {
  std::vector<float> d2(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) d2[i] = (pts[i].cast<float>() - q.cast<float>()).squaredNorm();
  const std::size_t m = std::min<std::size_t>(16, d2.size());
  std::partial_sort(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(m), d2.end());
  d2.resize(m);
  return d2;
}

std::vector<float> expected_knn(const std::vector<float>& nearest16, int k, double max_d) {
  std::vector<float> out;
  for (float d : nearest16) {
    if (static_cast<int>(out.size()) < k && d <= max_d * max_d) out.push_back(d);
  }
  return out;
}

TEST(VoxelMap, KeepsOnePointPerLeafNearestItsCentre) {
  sensors::Rng rng(11);
  VoxelMap map;  // leaf 0.5 m
  const auto pts = random_points(rng, 20000, 4.0);
  map.insert(pts);
  // Per leaf: the inserted point nearest the leaf centre.
  std::map<std::tuple<int, int, int>, std::pair<double, Eigen::Vector3d>> best;
  for (const auto& p : pts) {
    const Eigen::Vector3i c = (p / 0.5).array().floor().cast<int>();
    const Eigen::Vector3d centre = (c.cast<double>().array() + 0.5) * 0.5;
    const double d = (p.cast<float>() - centre.cast<float>()).squaredNorm();
    auto key = std::make_tuple(c.x(), c.y(), c.z());
    auto it = best.find(key);
    if (it == best.end() || d < it->second.first) best[key] = {d, p};
  }
  const auto stored = map.points();
  ASSERT_EQ(stored.size(), best.size());
  ASSERT_EQ(map.size(), best.size());
  for (const auto& s : stored) {
    const Eigen::Vector3i c = (s / 0.5).array().floor().cast<int>();
    const auto& b = best.at(std::make_tuple(c.x(), c.y(), c.z()));
    EXPECT_LT((s - b.second).norm(), 1e-5);
  }
}

TEST(VoxelMap, KnnMatchesBruteForce) {
  sensors::Rng rng(12);
  for (int leaves : {1, 2, 3}) {
    VoxelMapConfig cfg;
    cfg.leaf_size = 0.3;
    cfg.leaves_per_cell = leaves;
    VoxelMap map(cfg);
    // Points on surfaces (a street scan) and a random cloud, inserted in several batches.
    const test::Scene scene = test::make_street(60.0, rng);
    for (double s : {0.0, 10.0, 20.0}) {
      auto scan = test::scan(scene, test::street_pose(s), rng, 0.02, 600);
      for (auto& p : scan) p = test::street_pose(s) * p;
      map.insert(scan);
    }
    map.insert(random_points(rng, 3000, 30.0));
    const auto stored = map.points();
    std::uniform_real_distribution<double> u(-5.0, 40.0);
    Neighbours nb;
    for (int q = 0; q < 400; ++q) {
      const Eigen::Vector3d query(u(rng), u(rng) * 0.3, u(rng) * 0.1 + 1.0);
      const auto nearest16 = brute_nearest16(stored, query);
      for (int k : {1, 5, 8, 9, 16}) {  // 8 and below in SSE2 lanes, above by the scalar insertion
        for (double max_d : {0.4, std::sqrt(5.0), 50.0}) {
          map.knn(query, k, max_d, nb);
          const auto expected = expected_knn(nearest16, k, max_d);
          ASSERT_EQ(nb.count, static_cast<int>(expected.size())) << "k " << k << " max " << max_d;
          for (int i = 0; i < nb.count; ++i) {
            EXPECT_NEAR(nb.squared_distances[i], expected[i], 1e-4);
            EXPECT_NEAR((nb.points[i] - query.cast<float>()).squaredNorm(), nb.squared_distances[i], 1e-4);
          }
        }
      }
    }
  }
}

// The degeneracy evidence takes a far point's five-neighbour search from its wide one
// (fusion/degeneracy_evidence.cpp): the k nearest within r must be, bit for bit and in order,
// the first of the 16 nearest within a larger radius, whatever the cell size. (That also holds
// the SSE2 lanes of k <= 8 to the scalar insertion of k = 16, ties included.)
TEST(VoxelMap, KnnIsThePrefixOfAWiderSearch) {
  sensors::Rng rng(14);
  for (int leaves : {1, 2, 4}) {
    VoxelMapConfig cfg;
    cfg.leaf_size = 0.5;
    cfg.leaves_per_cell = leaves;
    VoxelMap map(cfg);
    const test::Scene scene = test::make_street(60.0, rng);
    auto scan = test::scan(scene, test::street_pose(0.0), rng, 0.02, 1800);
    map.insert(scan);
    Neighbours narrow, wide;
    int compared = 0;
    for (const Eigen::Vector3d& q : scan) {
      const double r = std::sqrt(5.0);
      map.knn(q, 16, std::max(r, 0.06 * q.norm()), wide);
      for (const int k : {5, 8}) {
        map.knn(q, k, r, narrow);
        int expected = 0;
        while (expected < std::min(wide.count, k) && wide.squared_distances[expected] <= r * r) ++expected;
        ASSERT_EQ(narrow.count, expected);
        for (int i = 0; i < narrow.count; ++i) {
          ASSERT_EQ(narrow.squared_distances[i], wide.squared_distances[i]);
          ASSERT_EQ(narrow.points[i], wide.points[i]);
        }
        compared += narrow.count;
      }
    }
    EXPECT_GT(compared, 1000);
  }
}

// The search radius bounds the points' float squared distances compared in double: a point on
// it counts, one beyond it by far less than a float's step does not.
TEST(VoxelMap, KnnRadiusIsInclusiveToTheLastBit) {
  VoxelMap map(VoxelMapConfig{0.01});
  const Eigen::Vector3d p(0.3, 0.0, 0.0), q(-0.3, 0.0, 0.0), far(0.0, 0.7, 0.0);
  map.insert(std::vector<Eigen::Vector3d>{p, q, far});
  const float d2 = p.cast<float>().squaredNorm();
  ASSERT_EQ(d2, q.cast<float>().squaredNorm());
  Neighbours nb;
  const double exact = std::sqrt(static_cast<double>(d2));
  for (const double r : {exact, std::nextafter(exact, 1.0), 0.5}) {
    map.knn(Eigen::Vector3d::Zero(), 3, r, nb);
    ASSERT_EQ(nb.count, r * r >= d2 ? 2 : 0) << r;
    for (int i = 0; i < nb.count; ++i) EXPECT_EQ(nb.squared_distances[i], d2);
  }
  // A bound 2e-12 below the float distance (far below a float's step, 6e-8) leaves both out.
  map.knn(Eigen::Vector3d::Zero(), 3, exact * (1.0 - 1e-12), nb);
  EXPECT_EQ(nb.count, 0);
  map.knn(Eigen::Vector3d::Zero(), 3, 1.0, nb);
  ASSERT_EQ(nb.count, 3);
  EXPECT_EQ(nb.squared_distances[2], far.cast<float>().squaredNorm());
}

// VoxelKey::coords floors without std::floor: it must agree with it everywhere, at integers,
// just below them, at -0, far out, and reject what cannot be packed.
TEST(VoxelKey, CoordsAreTheFloor) {
  const double inv = 2.0;  // 0.5 m voxels
  std::vector<double> xs = {0.0, -0.0, 0.25, -0.25, 0.5, -0.5, 1.0, -1.0, 1e-300, -1e-300, 7.75, -7.75};
  for (double v : {1.0, 3.0, 1000.0, 123456.5}) {
    xs.push_back(std::nextafter(v, 0.0));
    xs.push_back(-std::nextafter(v, 0.0));
    xs.push_back(std::nextafter(v, 2.0 * v));
    xs.push_back(-std::nextafter(v, 2.0 * v));
  }
  sensors::Rng rng(15);
  std::uniform_real_distribution<double> u(-4e5, 4e5);
  for (int i = 0; i < 20000; ++i) xs.push_back(u(rng));
  const double limit = static_cast<double>(VoxelKey::kLimit);
  for (double x : xs) {
    const auto c = VoxelKey::coords(Eigen::Vector3d(x, -x, 0.5 * x), inv);
    const double f[3] = {std::floor(x * inv), std::floor(-x * inv), std::floor(0.5 * x * inv)};
    ASSERT_TRUE(c.has_value()) << x;
    for (int i = 0; i < 3; ++i) ASSERT_EQ((*c)[i], static_cast<int>(f[i])) << x;
  }
  // The packable range ends at |floor| < 2^20 - 1.
  EXPECT_TRUE(VoxelKey::coords(Eigen::Vector3d(0.5 * (limit - 1.0), 0.0, 0.0), inv).has_value());
  EXPECT_FALSE(VoxelKey::coords(Eigen::Vector3d(0.5 * limit, 0.0, 0.0), inv).has_value());
  EXPECT_FALSE(VoxelKey::coords(Eigen::Vector3d(-0.5 * limit - 0.25, 0.0, 0.0), inv).has_value());
  EXPECT_TRUE(VoxelKey::coords(Eigen::Vector3d(-0.5 * limit + 0.75, 0.0, 0.0), inv).has_value());
  // The edges of the range test itself: x * inv = 1 - kLimit is in, 0.5 below it out, just under
  // kLimit in.
  EXPECT_TRUE(VoxelKey::coords(Eigen::Vector3d(-0.5 * limit + 0.5, 0.0, 0.0), inv).has_value());
  EXPECT_FALSE(VoxelKey::coords(Eigen::Vector3d(-0.5 * limit + 0.25, 0.0, 0.0), inv).has_value());
  EXPECT_TRUE(VoxelKey::coords(Eigen::Vector3d(std::nextafter(0.5 * limit, 0.0), 0.0, 0.0), inv).has_value());
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {std::nan(""), inf, -inf, 1e300, -1e300}) {
    EXPECT_FALSE(VoxelKey::coords(Eigen::Vector3d(0.0, bad, 0.0), inv).has_value()) << bad;
  }
}

TEST(VoxelMap, DeletesWhatFallsOutsideTheRegion) {
  sensors::Rng rng(13);
  VoxelMapConfig cfg;
  cfg.local_half_extent = 20.0;
  VoxelMap map(cfg);
  map.insert(random_points(rng, 50000, 60.0));
  const Eigen::Vector3d centre(10.0, -5.0, 0.0);
  const std::size_t before = map.size();
  const auto stored_before = map.points();
  const std::size_t removed = map.remove_outside(centre, 20.0);
  EXPECT_EQ(before - removed, map.size());
  EXPECT_GT(removed, 0u);
  for (const auto& p : map.points()) {
    // Whole 1 m cells are kept or dropped by their centre: at most half a cell beyond the box.
    EXPECT_LE(((p - centre).array().abs() - 20.0).maxCoeff(), 0.5 + 1e-6);
  }
  // Every point well inside is still there, exactly (its own nearest neighbour at distance 0).
  std::size_t inside = 0;
  Neighbours nb;
  for (const auto& p : stored_before) {
    if (((p - centre).array().abs() < 19.0).all()) {
      map.knn(p, 1, 0.01, nb);
      ASSERT_EQ(nb.count, 1);
      EXPECT_LT(nb.squared_distances[0], 1e-10);
      ++inside;
    }
  }
  EXPECT_GT(inside, 1000u);
  // Deleted cells are reused: inserting again does not grow the cell storage.
  const std::size_t bytes = map.memory_bytes();
  map.insert(random_points(rng, 20000, 20.0));
  EXPECT_LE(map.memory_bytes(), bytes);
}

TEST(VoxelMap, MemoryBoundedOverOneKilometre) {
  sensors::Rng rng(14);
  const test::Scene scene = test::make_street(1050.0, rng);
  VoxelMapConfig cfg;
  cfg.local_half_extent = 60.0;
  cfg.region_update_distance = 5.0;
  VoxelMap map(cfg);
  std::size_t early_bytes = 0, late_bytes = 0, max_points = 0;
  for (double s = 0.0; s <= 1000.0; s += 4.0) {
    const Eigen::Isometry3d T = test::street_pose(s);
    auto pts = test::scan(scene, T, rng, 0.02, 450, 60.0);
    for (auto& p : pts) p = T * p;
    map.insert(pts);
    map.update_region(T.translation());
    max_points = std::max(max_points, map.size());
    std::size_t& window_max = s <= 500.0 ? early_bytes : late_bytes;
    if (s >= 150.0) window_max = std::max(window_max, map.memory_bytes());
    for (const auto& p : s == 1000.0 ? map.points() : std::vector<Eigen::Vector3d>{}) {
      EXPECT_LT(std::abs(p.x() - T.translation().x()), 60.0 + 5.0 + 1.0);
    }
  }
  ASSERT_GT(early_bytes, 0u);
  // Once the window is full (about 120 m of street) the memory stops growing: the second half
  // of the kilometre needs no more than the first (a hash-table doubling at most).
  EXPECT_LT(static_cast<double>(late_bytes), 1.5 * static_cast<double>(early_bytes));
  EXPECT_LT(late_bytes, 32u << 20);
  EXPECT_GT(max_points, 10000u);
}

TEST(VoxelMap, BadInputIsHandled) {
  VoxelMap map;
  const double nan = std::nan("");
  const std::vector<Eigen::Vector3d> pts = {{nan, 0, 0}, {1e30, 0, 0}, {1, 1, 1}, {INFINITY, 1, 1}};
  EXPECT_EQ(map.insert(pts), 1u);
  Neighbours nb;
  map.knn(Eigen::Vector3d(nan, 0, 0), 5, 2.0, nb);
  EXPECT_EQ(nb.count, 0);
  map.knn(Eigen::Vector3d(1, 1, 1), 0, 2.0, nb);
  EXPECT_EQ(nb.count, 0);
  map.knn(Eigen::Vector3d(1, 1, 1), 99, 2.0, nb);  // clamped to kMax
  EXPECT_EQ(nb.count, 1);
  VoxelMap empty;
  empty.knn(Eigen::Vector3d::Zero(), 5, 2.0, nb);
  EXPECT_EQ(nb.count, 0);
  VoxelMapConfig bad;
  bad.leaf_size = 0.0;
  EXPECT_THROW(VoxelMap{bad}, std::invalid_argument);
  bad.leaf_size = 0.5;
  bad.leaves_per_cell = 5;
  EXPECT_THROW(VoxelMap{bad}, std::invalid_argument);
  EXPECT_THROW(map.remove_outside(Eigen::Vector3d(nan, 0, 0), 1.0), std::invalid_argument);
}

TEST(VoxelDownsampler, CentroidPerLeaf) {
  sensors::Rng rng(15);
  const auto pts = random_points(rng, 30000, 5.0);
  VoxelDownsampler ds(0.5);
  std::vector<Eigen::Vector3d> out;
  ds.apply(pts, out);
  std::map<std::tuple<int, int, int>, Eigen::Vector4d> sums;
  for (const auto& p : pts) {
    const Eigen::Vector3i c = (p / 0.5).array().floor().cast<int>();
    auto& s = sums.try_emplace(std::make_tuple(c.x(), c.y(), c.z()), Eigen::Vector4d::Zero()).first->second;
    s += Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  }
  ASSERT_EQ(out.size(), sums.size());
  for (const auto& p : out) {
    const Eigen::Vector3i c = (p / 0.5).array().floor().cast<int>();
    const auto& s = sums.at(std::make_tuple(c.x(), c.y(), c.z()));
    EXPECT_LT((p - s.head<3>() / s.w()).norm(), 1e-9);
  }
  // Reused buffers: a second call gives the same answer.
  std::vector<Eigen::Vector3d> again;
  ds.apply(pts, again);
  EXPECT_EQ(again, out);
  ds.apply(std::vector<Eigen::Vector3d>{}, again);
  EXPECT_TRUE(again.empty());
}

TEST(VoxelDownsampler, LeafSpreadIsTheLeafsCovariance) {
  // Far from the origin (100 m, as a VLP-16's far returns): the moments about each leaf's first
  // point keep the covariance exact to well below the noise.
  sensors::Rng rng(16);
  auto pts = random_points(rng, 20000, 3.0);
  for (auto& p : pts) p += Eigen::Vector3d(100.0, -80.0, 5.0);
  VoxelDownsampler ds(0.5, /*track_spread=*/true);
  std::vector<Eigen::Vector3d> out;
  ds.apply(pts, out);
  std::map<std::tuple<int, int, int>, std::vector<Eigen::Vector3d>> leaves;
  for (const auto& p : pts) {
    const Eigen::Vector3i c = (p / 0.5).array().floor().cast<int>();
    leaves[std::make_tuple(c.x(), c.y(), c.z())].push_back(p);
  }
  ASSERT_EQ(out.size(), leaves.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Eigen::Vector3i c = (out[i] / 0.5).array().floor().cast<int>();
    const auto& members = leaves.at(std::make_tuple(c.x(), c.y(), c.z()));
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : members) mean += p;
    mean /= static_cast<double>(members.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : members) cov += (p - mean) * (p - mean).transpose();
    cov /= static_cast<double>(members.size());
    const VoxelDownsampler::LeafSpread s = ds.spread(i);
    EXPECT_EQ(s.count, static_cast<int>(members.size()));
    EXPECT_LT((s.covariance - cov).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(ds.spread_at(out[i]), &ds.spread(i));  // by position, as the degeneracy test looks it up
  }
  EXPECT_EQ(ds.spread_at(Eigen::Vector3d::Zero()), nullptr);  // no point there
  EXPECT_THROW(ds.spread(out.size()), std::out_of_range);
  VoxelDownsampler plain(0.5);
  plain.apply(pts, out);
  EXPECT_THROW(plain.spread(0), std::logic_error);
}

// A scan's returns go through a per-ring memo of the last leaf (voxel_downsampler.cpp); the same
// points as plain vectors take the hash alone. Rings interleave, revisit a leaf after another one,
// lie beyond the memo (ring 200, 65535) and carry non-finite returns: the outputs, their order,
// counts and spreads must be the same to the bit.
TEST(VoxelDownsampler, RingMemoGivesTheHashesAnswer) {
  sensors::Rng rng(17);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  std::uniform_int_distribution<int> pick_ring(0, 5);
  const std::uint16_t rings[] = {0, 1, 15, 127, 200, 65535};
  std::vector<sensors::LidarPoint> scan;
  for (int i = 0; i < 20000; ++i) {
    sensors::LidarPoint p;
    // Runs of returns near one spot (a ring meeting the same leaf), then a jump elsewhere.
    const double cx = (i / 7) % 3, cy = (i / 21) % 2;
    p.x = static_cast<float>(cx + 0.3 * u(rng));
    p.y = static_cast<float>(cy + 0.3 * u(rng));
    p.z = static_cast<float>(0.3 * u(rng));
    p.ring = rings[pick_ring(rng)];
    if (i % 997 == 0) p.x = std::numeric_limits<float>::quiet_NaN();
    scan.push_back(p);
  }
  std::vector<Eigen::Vector3d> plain;
  for (const auto& p : scan) plain.emplace_back(p.x, p.y, p.z);
  VoxelDownsampler memo(0.25, /*track_spread=*/true), hash(0.25, /*track_spread=*/true);
  std::vector<Eigen::Vector3d> out_memo, out_hash;
  memo.apply(std::span<const sensors::LidarPoint>(scan), out_memo);
  hash.apply(std::span<const Eigen::Vector3d>(plain), out_hash);
  ASSERT_GT(out_hash.size(), 100u);
  ASSERT_EQ(out_memo, out_hash);  // same leaves, same order, same sums
  for (std::size_t i = 0; i < out_hash.size(); ++i) {
    EXPECT_EQ(memo.spread(i).count, hash.spread(i).count) << i;
    EXPECT_EQ(memo.spread(i).covariance, hash.spread(i).covariance) << i;
    EXPECT_EQ(memo.count_at(out_memo[i]), hash.count_at(out_hash[i])) << i;
  }
}

}  // namespace
}  // namespace afrlio::fusion
