#pragma once
// The run folder (../shared/spec/outputs.md). A folder is complete only when `metrics.json`
// exists and `INCOMPLETE` does not: the marker is written first, says what is missing, and is
// removed last, so an interrupted run never looks complete.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/run/frame_record.hpp"

namespace afrlio::tools {

inline constexpr const char* kIncompleteMarker = "INCOMPLETE";

// Creates the folder (throws std::runtime_error naming it when it cannot be written) and writes
// the INCOMPLETE marker.
void begin_run_folder(const std::filesystem::path& dir);
// Rewrites the marker with a reason (interrupted, failed) and the files still missing.
void mark_run_incomplete(const std::filesystem::path& dir, const std::string& reason);
// True when the folder holds a complete run.
bool run_folder_complete(const std::filesystem::path& dir);

// groundtruth.tum, estimate.tum, odometry.tum, timeline.csv and gps.csv.
void write_run_tables(const std::filesystem::path& dir, const std::vector<FrameRecord>& frames,
                      const std::vector<double>& position_errors,
                      const std::vector<GpsRecord>& gps);
// metrics.json, then removes the marker.
void finish_run_folder(const std::filesystem::path& dir, const nlohmann::json& metrics);

}  // namespace afrlio::tools
