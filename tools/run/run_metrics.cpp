#include "tools/run/run_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "tools/io/metrics_json.hpp"
#include "tools/run/switch_scoring.hpp"

namespace afrlio::tools {
namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

nlohmann::json opt(const std::optional<double>& v) { return finite_or_null(v); }

}  // namespace

std::vector<std::pair<double, double>> degraded_intervals(
    const std::vector<std::pair<double, bool>>& scans, double max_gap) {
  std::vector<std::pair<double, double>> out;
  for (const auto& [t, degraded] : scans) {
    if (!degraded) continue;
    if (!out.empty() && t - out.back().second <= max_gap)
      out.back().second = t;
    else
      out.emplace_back(t, t);
  }
  return out;
}

nlohmann::json run_metrics(const RunIdentity& id, const std::vector<FrameRecord>& frames,
                           const std::vector<double>& position_errors,
                           std::optional<double> ape_rmse, std::optional<double> rpe_rmse,
                           const std::vector<GpsRecord>& gps,
                           const std::vector<std::pair<double, bool>>& degraded_scans,
                           const TruthMetrics& truth, const RunTiming& timing, bool gps_off) {
  nlohmann::json m;
  m["scenario"] = id.scenario;
  m["method"] = id.method;
  m["gps"] = id.gps;
  m["seed"] = id.seed;
  m["duration_s"] = id.duration_s;
  double distance = 0.0;
  for (std::size_t i = 1; i < frames.size(); ++i)
    distance += (frames[i].T_world_body_true.translation() -
                 frames[i - 1].T_world_body_true.translation())
                    .norm();
  m["distance_m"] = distance;
  m["frames"] = frames.size();
  m["ape_rmse_m"] = opt(ape_rmse);
  m["rpe_rmse_m"] = opt(rpe_rmse);
  const double final_error = position_errors.empty() ? kNaN : position_errors.back();
  double max_error = position_errors.empty() ? kNaN : 0.0;
  bool finite = ape_rmse.has_value();
  for (double e : position_errors) {
    if (!std::isfinite(e)) finite = false;
    max_error = std::max(max_error, e);
  }
  m["final_error_m"] = finite_or_null(final_error);
  m["max_error_m"] = finite_or_null(max_error);
  m["failed"] = !finite || !(max_error <= std::max(kFailMinError, kFailFraction * distance));

  // Mode switches, and the degradation truth they answer.
  nlohmann::json switches = nlohmann::json::array();
  std::vector<ModeSwitch> mode_switches;
  for (std::size_t i = 1; i < frames.size(); ++i)
    if (frames[i].mode != frames[i - 1].mode) {
      mode_switches.push_back({frames[i].t, frames[i].mode == fusion::Mode::kRadar});
      switches.push_back({{"t", frames[i].t},
                          {"to", frames[i].mode == fusion::Mode::kLidar ? "lidar" : "radar"}});
    }
  m["switches"] = switches;

  const auto intervals = degraded_intervals(degraded_scans, 0.35);
  nlohmann::json gt = nlohmann::json::array();
  for (const auto& [a, b] : intervals) gt.push_back({a, b});
  const SwitchScore score = score_switches(intervals, mode_switches);
  auto mean = [](const std::vector<double>& v) -> std::optional<double> {
    if (v.empty()) return std::nullopt;
    double s = 0.0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  m["degradation"] = {{"gt_intervals", gt},
                      {"detection_delay_s", opt(mean(score.detection))},
                      {"recovery_delay_s", opt(mean(score.recovery))},
                      {"false_switches", score.false_switches},
                      {"detected_intervals", score.detection.size()}};

  // GPS: rejected = left out (weight 0); down-weighted = weight below 1.
  int fixes = 0, outliers = 0, rejected = 0, outliers_caught = 0, inliers = 0, inliers_accepted = 0;
  for (const auto& g : gps) {
    if (!g.fix) continue;
    ++fixes;
    const bool left_out = !(g.weight > 0.0);
    rejected += left_out;
    if (g.outlier_gt) {
      ++outliers;
      outliers_caught += !(g.weight >= 1.0);
    } else {
      ++inliers;
      inliers_accepted += !left_out;
    }
  }
  auto frac = [](int a, int b) -> std::optional<double> {
    if (b == 0) return std::nullopt;
    return double(a) / double(b);
  };
  m["gps"] = {{"fixes", fixes},
              {"outliers_gt", outliers},
              {"rejected", gps_off ? nlohmann::json(nullptr) : nlohmann::json(rejected)},
              {"outlier_recall", gps_off ? nlohmann::json(nullptr) : opt(frac(outliers_caught, outliers))},
              {"inlier_acceptance",
               gps_off ? nlohmann::json(nullptr) : opt(frac(inliers_accepted, inliers))}};
  m["radar"] = {{"ego_velocity_rmse_mps", opt(truth.ego_velocity_rmse())},
                {"dynamic_precision", opt(truth.dynamic_precision())},
                {"dynamic_recall", opt(truth.dynamic_recall())}};
  m["lidar"] = {{"dynamic_removed_recall", opt(truth.lidar_dynamic_removed_recall())},
                {"static_removed_rate", opt(truth.lidar_static_removed_rate())}};
  m["timing"] = {{"wall_s", timing.wall_s},
                 {"realtime_factor", finite_or_null(id.duration_s / timing.wall_s)},
                 {"fusion_ms_per_frame_median", finite_or_null(percentile(timing.fusion_ms, 0.5))},
                 {"fusion_ms_per_frame_p99", finite_or_null(percentile(timing.fusion_ms, 0.99))}};
  return m;
}

}  // namespace afrlio::tools
