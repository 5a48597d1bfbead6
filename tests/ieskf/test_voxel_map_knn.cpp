// The kNN's sorted list of the k nearest (fusion/detail/sorted_lanes.hpp): the order of ties,
// and the SSE2 lanes against the scalar insertion.
#include <algorithm>
#include <array>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "fusion/detail/sorted_lanes.hpp"
#include "fusion/voxel_map.hpp"

namespace afrlio::fusion {
namespace {

// Ties (a lattice seen from a cell centre: dozens of points at each distance) keep the order in
// which the search met them, in the SSE2 lanes (k <= 8) as in the scalar insertion (k = 16).
TEST(VoxelMap, KnnTiesInTheOrderFound) {
  for (int leaves : {1, 2}) {
    VoxelMap map(VoxelMapConfig{.leaf_size = 1.0, .leaves_per_cell = leaves});
    std::vector<Eigen::Vector3d> lattice;
    for (int x = -4; x <= 4; ++x)
      for (int y = -4; y <= 4; ++y)
        for (int z = -4; z <= 4; ++z) lattice.emplace_back(x + 0.5, y + 0.5, z + 0.5);
    map.insert(lattice);
    Neighbours narrow, wide;
    for (const Eigen::Vector3d& q : {Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(1.0, 0.0, 0.0),
                                     Eigen::Vector3d(0.5, 0.5, 0.0), Eigen::Vector3d(-1.0, 2.0, 1.0)}) {
      map.knn(q, 16, 10.0, wide);
      ASSERT_EQ(wide.count, 16);
      int ties = 0;
      for (int i = 0; i + 1 < 8; ++i) ties += wide.squared_distances[i] == wide.squared_distances[i + 1];
      ASSERT_GE(ties, 1) << "the test needs ties among the first eight";
      for (const int k : {1, 3, 5, 8}) {
        map.knn(q, k, 10.0, narrow);
        ASSERT_EQ(narrow.count, k);
        for (int i = 0; i < k; ++i) {
          EXPECT_EQ(narrow.squared_distances[i], wide.squared_distances[i]);
          EXPECT_EQ(narrow.points[i], wide.points[i]) << "k " << k << ", neighbour " << i;
        }
      }
    }
  }
}

// The kNN's sorted list in SSE2 lanes and by the scalar insertion (the build without SSE2) keep
// the same k nearest in the same order, ties included, whatever the order they are offered in.
TEST(VoxelMap, SortedLanesMatchTheScalarInsertion) {
  std::mt19937 gen(5);
  std::uniform_int_distribution<int> coarse(0, 12);  // few distinct values: many ties
  std::uniform_real_distribution<float> fine(0.0f, 3.0f);
  const float empty = 2.5f;
  for (int trial = 0; trial < 3000; ++trial) {
    const int k = 1 + trial % 16;
    const int n = trial % 41;
    voxel_map_detail::SortedList scalar(empty, k);
#if defined(__SSE2__)
    voxel_map_detail::SortedLanes<4> lanes(empty);
#endif
    std::vector<std::pair<float, std::int32_t>> offered;
    for (int i = 0; i < n; ++i) {
      const float d2 = trial % 2 ? 0.25f * float(coarse(gen)) : fine(gen);
      if (d2 < empty) offered.emplace_back(d2, i);
      scalar.offer(d2, i);
#if defined(__SSE2__)
      lanes.offer(d2, i);
#endif
    }
    std::stable_sort(offered.begin(), offered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::array<float, 16> ds, dl;
    std::array<std::int32_t, 16> is, il;
    scalar.store(ds.data(), is.data());
    const int kept = std::min<int>(k, static_cast<int>(offered.size()));
    for (int j = 0; j < 16; ++j) {
      if (j < kept) {
        ASSERT_EQ(ds[j], offered[static_cast<std::size_t>(j)].first) << "trial " << trial << " entry " << j;
        ASSERT_EQ(is[j], offered[static_cast<std::size_t>(j)].second) << "trial " << trial << " entry " << j;
      } else if (j < k) {
        ASSERT_EQ(ds[j], empty);
      }
    }
#if defined(__SSE2__)
    lanes.store(dl.data(), il.data());
    for (int j = 0; j < k && ds[j] < empty; ++j) {
      ASSERT_EQ(dl[j], ds[j]) << "trial " << trial << " lane " << j;
      ASSERT_EQ(il[j], is[j]) << "trial " << trial << " lane " << j;
    }
    EXPECT_EQ(lanes.distance(k - 1), scalar.distance(k - 1));
#endif
  }
}

}  // namespace
}  // namespace afrlio::fusion
