#pragma once
// metrics.json of one run (../shared/spec/outputs.md), from the run's records and the truth.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/run/frame_record.hpp"
#include "tools/run/truth_metrics.hpp"

namespace afrlio::tools {

struct RunIdentity {
  std::string scenario, method, gps;
  std::uint64_t seed = 0;
  double duration_s = 0.0;
};

struct RunTiming {
  double wall_s = 0.0;
  std::vector<double> fusion_ms;  // per frame
};

// The simulator's degraded intervals [start, end] from per-scan truth (stamp, degraded).
std::vector<std::pair<double, double>> degraded_intervals(
    const std::vector<std::pair<double, bool>>& scans, double max_gap);

// A run failed (diverged) when any estimate is non-finite or its position error (after the
// APE alignment) exceeds max(kFailMinError, kFailFraction * distance).
inline constexpr double kFailMinError = 20.0;   // m
inline constexpr double kFailFraction = 0.2;

nlohmann::json run_metrics(const RunIdentity& id, const std::vector<FrameRecord>& frames,
                           const std::vector<double>& position_errors,
                           std::optional<double> ape_rmse, std::optional<double> rpe_rmse,
                           const std::vector<GpsRecord>& gps,
                           const std::vector<std::pair<double, bool>>& degraded_scans,
                           const TruthMetrics& truth, const RunTiming& timing, bool gps_off);

}  // namespace afrlio::tools
