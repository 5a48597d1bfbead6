// `afrlio simulate` writes the dataset of issue 4, readable back with the same point order.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tools/io/pcd.hpp"

namespace {

int run(const std::string& args, std::string* text = nullptr) {
  const std::string cmd = std::string(AFRLIO_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  std::string out;
  while (fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int raw = pclose(pipe);
  if (text) *text = out;
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

std::size_t lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::size_t n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

}  // namespace

TEST(SimulateCli, WritesTheDataset) {
  const auto dir = std::filesystem::temp_directory_path() / "afrlio_tests" / "simulate_demo";
  std::filesystem::remove_all(dir);
  std::string text;
  const std::string scenario = std::string(AFRLIO_SOURCE_DIR) + "/scenarios/demo.yaml";
  ASSERT_EQ(run("simulate " + scenario + " --out " + dir.string() + " --duration 1 --quiet", &text),
            0)
      << text;
  for (const char* f : {"README.md", "frames.csv", "groundtruth.tum", "extrinsics.yaml", "imu.csv",
                        "gnss.csv", "gnss_truth.csv", "lidar_degradation.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  EXPECT_EQ(lines(dir / "imu.csv"), 201u);  // header + 200 samples
  EXPECT_EQ(lines(dir / "groundtruth.tum"), 200u);
  const auto cloud = afrlio::tools::read_pcd(dir / "lidar" / "000000.pcd");
  const auto truth = afrlio::tools::read_pcd(dir / "lidar_truth" / "000000.pcd");
  ASSERT_EQ(cloud.fields.size(), 6u);
  EXPECT_EQ(cloud.fields[4].name, "ring");
  EXPECT_EQ(cloud.fields[5].name, "time");
  EXPECT_GT(cloud.rows(), 5000u);
  EXPECT_EQ(cloud.rows(), truth.rows());
  for (std::size_t i = 0; i < cloud.rows(); ++i) {
    ASSERT_LE(cloud.at(i, 4), 15.0);
    ASSERT_GE(cloud.at(i, 5), 0.0);
    // One rotation at 10 Hz (0.1 s) holds 1809 firings of 55.296 us, the last one ending
    // 15 x 2.304 us after it starts: a point's time reaches just past 0.1 s.
    ASSERT_LT(cloud.at(i, 5), 1809 * 55.296e-6);
    // range_true agrees with the measured range to the noise (3 cm x 6 sigma) for solid returns.
    if (truth.at(i, 0) != 2) {
      const double r = std::sqrt(cloud.at(i, 0) * cloud.at(i, 0) + cloud.at(i, 1) * cloud.at(i, 1) +
                                 cloud.at(i, 2) * cloud.at(i, 2));
      ASSERT_NEAR(r, truth.at(i, 2), 0.2);
    }
  }
  const auto radar = afrlio::tools::read_pcd(dir / "radar" / "000000.pcd");
  EXPECT_EQ(radar.fields[3].name, "doppler");
  EXPECT_EQ(radar.rows(), afrlio::tools::read_pcd(dir / "radar_truth" / "000000.pcd").rows());
}

TEST(SimulateCli, BadInputExitsTwo) {
  std::string text;
  EXPECT_EQ(run("simulate /nonexistent.yaml --out /tmp/x", &text), 2);
  EXPECT_EQ(run("simulate", &text), 2);
}
