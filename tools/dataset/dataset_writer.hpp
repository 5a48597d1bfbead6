#pragma once
// Writes the simulated streams as a dataset folder other tools can read (issue 4, `afrlio
// simulate`); the folder's README.md documents every file.
#include <filesystem>
#include <fstream>
#include <string>

#include "sim/bridge.hpp"

namespace afrlio::tools {

class DatasetWriter {
 public:
  // Creates `dir` (and its lidar/, lidar_truth/, radar/, radar_truth/ folders).
  DatasetWriter(const std::filesystem::path& dir, const sim::SensorRig& rig,
                const std::string& scenario_name, std::uint64_t seed);
  void write(const sim::SensorEvent& event, const sensors::BodyState& body_at_imu);
  // Flushes everything and writes README.md last: a folder without it is incomplete.
  void finish(double duration);

 private:
  std::filesystem::path dir_;
  std::string scenario_;
  std::uint64_t seed_;
  std::ofstream frames_, groundtruth_, imu_, gnss_, gnss_truth_, degradation_;
  std::size_t lidar_count_ = 0, radar_count_ = 0, imu_count_ = 0, gnss_count_ = 0;
};

}  // namespace afrlio::tools
