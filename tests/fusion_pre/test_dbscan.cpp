// DBSCAN against a brute-force transcription of the textbook algorithm (Ester et al. 1996, with
// the border rule as Schubert et al. 2017 restate it) on random data: labels, core points and
// cluster numbering must be identical.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "fusion/dbscan.hpp"

namespace afrlio::fusion {
namespace {

constexpr int kUndefined = -2;

struct Reference {
  std::vector<int> labels;
  std::vector<std::uint8_t> core;
  int clusters = 0;
};

// Linear-scan RangeQuery: every j with |p_i - p_j| <= eps (and the speed gate), i included.
std::vector<int> range_query(const std::vector<Eigen::Vector3d>& p, const std::vector<double>& s,
                             int i, double eps, double eps_speed) {
  std::vector<int> n;
  for (int j = 0; j < static_cast<int>(p.size()); ++j) {
    if (dbscan_squared_distance(p[i], p[j]) > eps * eps) continue;
    if (!s.empty() && !(std::abs(s[i] - s[j]) <= eps_speed)) continue;
    n.push_back(j);
  }
  return n;
}

// DBSCAN(DB, eps, minPts) as printed in Schubert et al. 2017, Algorithm 1.
Reference reference_dbscan(const std::vector<Eigen::Vector3d>& p, const std::vector<double>& s,
                           double eps, int min_pts, double eps_speed) {
  const int n = static_cast<int>(p.size());
  Reference r;
  r.labels.assign(n, kUndefined);
  r.core.assign(n, 0);
  for (int i = 0; i < n; ++i)
    r.core[i] = range_query(p, s, i, eps, eps_speed).size() >= static_cast<std::size_t>(min_pts);
  int C = 0;
  for (int P = 0; P < n; ++P) {
    if (r.labels[P] != kUndefined) continue;
    const std::vector<int> N = range_query(p, s, P, eps, eps_speed);
    if (static_cast<int>(N.size()) < min_pts) {
      r.labels[P] = kDbscanNoise;
      continue;
    }
    r.labels[P] = C;
    std::vector<int> S;
    for (int q : N)
      if (q != P) S.push_back(q);
    for (std::size_t k = 0; k < S.size(); ++k) {
      const int Q = S[k];
      if (r.labels[Q] == kDbscanNoise) r.labels[Q] = C;
      if (r.labels[Q] != kUndefined) continue;
      r.labels[Q] = C;
      const std::vector<int> NQ = range_query(p, s, Q, eps, eps_speed);
      if (static_cast<int>(NQ.size()) >= min_pts) S.insert(S.end(), NQ.begin(), NQ.end());
    }
    ++C;
  }
  r.clusters = C;
  return r;
}

// Blobs of random size and density plus uniform background noise.
std::vector<Eigen::Vector3d> clumpy(std::mt19937_64& rng, int n, double extent) {
  std::uniform_real_distribution<double> u(-extent, extent), w(0.05, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Eigen::Vector3d> centers(1 + n / 40);
  std::vector<double> widths(centers.size());
  for (std::size_t c = 0; c < centers.size(); ++c) {
    centers[c] = Eigen::Vector3d(u(rng), u(rng), u(rng) * 0.3);
    widths[c] = w(rng);
  }
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) {
    if (i % 4 == 3) {
      p.emplace_back(u(rng), u(rng), u(rng) * 0.3);
    } else {
      const std::size_t c = rng() % centers.size();
      p.push_back(centers[c] + widths[c] * Eigen::Vector3d(g(rng), g(rng), g(rng)));
    }
  }
  return p;
}

void expect_equal(const DbscanResult& got, const Reference& want) {
  ASSERT_EQ(got.cluster.size(), want.labels.size());
  EXPECT_EQ(got.num_clusters, want.clusters);
  EXPECT_EQ(got.core, want.core);
  EXPECT_EQ(got.cluster, want.labels);
}

TEST(Dbscan, MatchesBruteForceOnRandomData) {
  std::mt19937_64 rng(2024);
  int compared = 0, with_border = 0;
  for (int n : {0, 1, 2, 17, 120, 400, 900}) {
    for (double eps : {0.3, 0.8, 1.5}) {
      for (int min_pts : {1, 2, 3, 5, 9}) {
        const auto p = clumpy(rng, n, 6.0);
        DbscanConfig cfg;
        cfg.eps = eps;
        cfg.min_points = min_pts;
        cfg.eps_speed = std::numeric_limits<double>::infinity();
        const Reference ref = reference_dbscan(p, {}, eps, min_pts, cfg.eps_speed);
        const DbscanResult got = dbscan(p, {}, cfg);
        expect_equal(got, ref);
        for (int i = 0; i < n; ++i) with_border += !ref.core[i] && ref.labels[i] >= 0;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 105);
  EXPECT_GT(with_border, 100);  // border points were exercised
}

TEST(Dbscan, MatchesBruteForceWithSpeedGate) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> sp(-3.0, 3.0);
  for (int trial = 0; trial < 30; ++trial) {
    const auto p = clumpy(rng, 300, 4.0);
    std::vector<double> s(p.size());
    for (double& v : s) v = std::round(sp(rng) * 4.0) / 4.0;  // ties at exactly eps_speed
    DbscanConfig cfg;
    cfg.eps = 0.7;
    cfg.min_points = 3;
    cfg.eps_speed = 0.5;
    expect_equal(dbscan(p, s, cfg), reference_dbscan(p, s, cfg.eps, cfg.min_points, cfg.eps_speed));
  }
}

TEST(Dbscan, NeighbourhoodIsClosedAtEps) {
  // Integer grid with eps = 1: the four axis neighbours lie at exactly eps and must count.
  std::vector<Eigen::Vector3d> p;
  for (int x = 0; x < 6; ++x)
    for (int y = 0; y < 6; ++y) p.emplace_back(x, y, 0.0);
  p.emplace_back(20.0, 20.0, 0.0);  // isolated
  DbscanConfig cfg;
  cfg.eps = 1.0;
  cfg.min_points = 5;  // interior points: itself + 4 at exactly 1.0
  const DbscanResult r = dbscan(p, {}, cfg);
  expect_equal(r, reference_dbscan(p, {}, 1.0, 5, cfg.eps_speed));
  EXPECT_EQ(r.num_clusters, 1);
  EXPECT_TRUE(r.core[7]);    // (1, 1): itself and 4 at exactly eps
  EXPECT_FALSE(r.core[1]);   // (0, 1): 4 in its neighbourhood, next to the core point (1, 1)
  EXPECT_EQ(r.cluster[1], 0);  // so a border point
  EXPECT_EQ(r.cluster[0], kDbscanNoise);  // corner (0, 0): no core point within eps
  EXPECT_EQ(r.cluster.back(), kDbscanNoise);
}

TEST(Dbscan, BorderPointKeepsTheFirstCluster) {
  // Two dense groups, one border point between them within eps of a core point of each: it
  // belongs to the cluster started first (the one holding the lowest-index core point).
  std::vector<Eigen::Vector3d> p = {{0, 0, 0},   {0.1, 0, 0}, {0.2, 0, 0}, {0.3, 0, 0},
                                    {1.9, 0, 0}, {2.0, 0, 0}, {2.1, 0, 0}, {2.2, 0, 0},
                                    {1.1, 0, 0}};
  DbscanConfig cfg;
  cfg.eps = 0.85;
  cfg.min_points = 4;
  const DbscanResult r = dbscan(p, {}, cfg);
  expect_equal(r, reference_dbscan(p, {}, cfg.eps, cfg.min_points, cfg.eps_speed));
  ASSERT_EQ(r.num_clusters, 2);
  EXPECT_FALSE(r.core[8]);
  EXPECT_EQ(r.cluster[8], 0);
  EXPECT_EQ(r.cluster[0], 0);
  EXPECT_EQ(r.cluster[7], 1);
  // Reversed order: the right group is started first and gets the border point.
  std::vector<Eigen::Vector3d> q(p.rbegin() + 1, p.rend());
  q.push_back(p.back());
  const DbscanResult rq = dbscan(q, {}, cfg);
  expect_equal(rq, reference_dbscan(q, {}, cfg.eps, cfg.min_points, cfg.eps_speed));
  EXPECT_EQ(rq.cluster[8], 0);
  EXPECT_NEAR(q[0].x(), 2.2, 1e-12);
}

TEST(Dbscan, BadInputThrows) {
  std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {1, 0, 0}};
  DbscanConfig cfg;
  cfg.eps = 0.0;
  EXPECT_THROW(dbscan(p, {}, cfg), std::invalid_argument);
  cfg = {};
  cfg.min_points = 0;
  EXPECT_THROW(dbscan(p, {}, cfg), std::invalid_argument);
  cfg = {};
  std::vector<double> s = {1.0};
  EXPECT_THROW(dbscan(p, s, cfg), std::invalid_argument);
  p[1].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(dbscan(p, {}, cfg), std::invalid_argument);
}

}  // namespace
}  // namespace afrlio::fusion
