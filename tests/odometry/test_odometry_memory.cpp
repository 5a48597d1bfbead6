// Map memory stays bounded over a 1 km run (issue 6 speed gate): cells far from the robot are
// deleted, so the memory at the end of the run is no larger than in its middle.
#include <gtest/gtest.h>

#include "gate_report.hpp"

namespace afrlio::odometry_test {
namespace {

TEST(OdometryMemory, BoundedOverOneKilometre) {
  RunOptions o;
  o.methods = {fusion::Method::kAfrlio};
  const Scene scene = highway_scene();
  const auto results = run_scene(scene, o);
  const auto& r = results.front();
  print_summary("highway", results);
  const double length = path_length(r.frames);
  ASSERT_GT(length, 1000.0);
  std::printf("[highway] map memory: max %.1f MB, at the end %.1f MB\n", r.max_map_memory_bytes / 1e6,
              r.map_memory_bytes / 1e6);
  // The local region is a 300 m box (150 m per side): once the robot is 300 m along, as much is
  // deleted behind it as is added ahead. The memory over the last 400 m may not exceed that over
  // 300..600 m by more than a quarter (the hash tables grow in powers of two).
  std::size_t middle = 0, last = 0;
  double s = 0.0;
  for (std::size_t i = 0; i < r.frames.size(); ++i) {
    if (i > 0) s += (r.frames[i].T_true.translation() - r.frames[i - 1].T_true.translation()).norm();
    if (s >= 300.0 && s < 600.0) middle = std::max(middle, r.frames[i].map_bytes);
    if (s >= length - 400.0) last = std::max(last, r.frames[i].map_bytes);
  }
  std::printf("[highway] map memory 300..600 m: %.1f MB, last 400 m: %.1f MB\n", middle / 1e6, last / 1e6);
  ASSERT_GT(middle, 0u);
  EXPECT_LE(double(last), 1.25 * double(middle));
  EXPECT_TRUE(r.all_finite);
}

}  // namespace
}  // namespace afrlio::odometry_test
