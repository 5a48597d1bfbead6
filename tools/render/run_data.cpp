#include "tools/render/run_data.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tools/eval/association.hpp"
#include "tools/eval/umeyama.hpp"
#include "tools/io/pcd.hpp"
#include "tools/render/csv_table.hpp"
#include "tools/scenario/loader.hpp"

namespace afrlio::tools {
namespace {

void require_file(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file))
    throw RenderInputError(file.string() + " is missing (expected in every run folder)");
}

// Prefixes the file name unless the message already names it.
std::string naming(const std::filesystem::path& file, const std::string& message) {
  if (message.find(file.filename().string()) != std::string::npos) return message;
  return file.string() + ": " + message;
}

GpsClass parse_class(const CsvTable& t, std::size_t row, std::size_t col) {
  const std::string& s = t.cell(row, col);
  if (s == "normal") return GpsClass::kNormal;
  if (s == "uncertain") return GpsClass::kUncertain;
  if (s == "abnormal") return GpsClass::kAbnormal;
  if (s == "none" || s.empty() || s == "nan") return GpsClass::kNone;
  t.fail(row, col, "expected normal, uncertain, abnormal or none");
}

bool parse_flag(const CsvTable& t, std::size_t row, std::size_t col) {
  const std::string& s = t.cell(row, col);
  if (s == "true") return true;
  if (s == "false") return false;
  const double v = t.number(row, col);
  if (std::isnan(v)) return false;
  if (v != 0.0 && v != 1.0) t.fail(row, col, "expected 0 or 1");
  return v == 1.0;
}

double finite_time(const CsvTable& t, std::size_t row, std::size_t col) {
  const double v = t.number(row, col);
  if (!std::isfinite(v)) t.fail(row, col, "a time must be a finite number");
  return v;
}

// The rows of a CSV file that must exist, sorted by their time (column "t", finite): `columns(t)`
// looks the other columns up once and returns the function fill(r, row) that reads the rest of
// row r into `row`.
template <typename Row, typename Columns>
std::vector<Row> read_stamped_rows(const std::filesystem::path& file, Columns columns) {
  require_file(file);
  const CsvTable t = CsvTable::read(file);
  const std::size_t c_t = t.require("t");
  const auto fill = columns(t);
  std::vector<Row> rows;
  rows.reserve(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    Row row;
    row.t = finite_time(t, r, c_t);
    fill(r, row);
    rows.push_back(row);
  }
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.t < b.t; });
  return rows;
}

Trajectory read_trajectory(const std::filesystem::path& file) {
  require_file(file);
  try {
    return read_tum(file);
  } catch (const std::exception& e) {
    throw RenderInputError(naming(file, e.what()));
  }
}

// `afrlio run`'s default folder name is <scenario>-<method>-<gps>-<seed>: the policy when
// metrics.json does not say it (its "gps" key holds the fix figures), only when the scenario,
// method and seed of the name are those of metrics.json. Empty otherwise.
std::string policy_from_folder_name(const std::filesystem::path& rundir, const RunSummary& s) {
  std::string name = std::filesystem::path(rundir).lexically_normal().filename().string();
  if (name.empty()) name = std::filesystem::path(rundir).lexically_normal().parent_path().filename().string();
  if (s.scenario.empty() || s.method.empty() || !s.seed) return {};
  std::string prefix = s.scenario;
  prefix.append(1, '-').append(s.method).append(1, '-');
  std::string suffix(1, '-');
  suffix.append(std::to_string(*s.seed));
  if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return {};
  const std::string policy = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  for (const char* known : {"adaptive", "threshold", "constant", "off"})
    if (policy == known) return policy;
  return {};
}

}  // namespace

std::vector<TimelineRow> read_timeline(const std::filesystem::path& file) {
  const auto rows = read_stamped_rows<TimelineRow>(file, [](const CsvTable& t) {
    const std::size_t c_mode = t.require("mode"), c_deg = t.require("gt_lidar_degraded"),
                      c_err = t.require("position_error"), c_lambda = t.require("gps_lambda"),
                      c_weight = t.require("gps_weight"), c_class = t.require("gps_class");
    return [=, &t](std::size_t r, TimelineRow& row) {
      const std::string& mode = t.cell(r, c_mode);
      if (mode == "lidar") {
        row.mode = OdometryMode::kLidar;
      } else if (mode == "radar") {
        row.mode = OdometryMode::kRadar;
      } else {
        t.fail(r, c_mode, "expected lidar or radar");
      }
      row.gt_lidar_degraded = parse_flag(t, r, c_deg);
      row.position_error = t.number(r, c_err);
      row.gps_lambda = t.number(r, c_lambda);
      row.gps_weight = t.number(r, c_weight);
      row.gps_class = parse_class(t, r, c_class);
    };
  });
  if (rows.empty()) throw RenderInputError(file.string() + " has a header but no frame");
  return rows;
}

std::vector<GpsFixRecord> read_gps_csv(const std::filesystem::path& file) {
  return read_stamped_rows<GpsFixRecord>(file, [](const CsvTable& t) {
    const std::size_t c_x = t.require("x"), c_y = t.require("y"), c_z = t.require("z"),
                      c_class = t.require("class"), c_weight = t.require("weight"),
                      c_lambda = t.require("lambda"), c_out = t.require("outlier_gt");
    return [=, &t](std::size_t r, GpsFixRecord& f) {
      f.p_world = {t.number(r, c_x), t.number(r, c_y), t.number(r, c_z)};
      for (const std::size_t c : {c_x, c_y})
        if (!std::isfinite(t.number(r, c))) t.fail(r, c, "a fix position must be finite");
      f.gps_class = parse_class(t, r, c_class);
      f.weight = t.number(r, c_weight);
      if (std::isfinite(f.weight) && (f.weight < 0.0 || f.weight > 1.0))
        t.fail(r, c_weight, "a weight must lie in [0, 1]");
      f.lambda = t.number(r, c_lambda);
      f.outlier_gt = parse_flag(t, r, c_out);
    };
  });
}

RunSummary read_run_summary(const std::filesystem::path& file) {
  require_file(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw RenderInputError(file.string() + " cannot be opened");
  std::ostringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw RenderInputError(file.string() + " is not valid JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw RenderInputError(file.string() + " is not a JSON object");
  const auto bad = [&](const std::string& key, const std::string& expected) {
    return RenderInputError(file.string() + ": key \"" + key + "\" must be " + expected);
  };
  const auto text_of = [&](const char* key) -> std::optional<std::string> {
    if (!j.contains(key) || j[key].is_null()) return std::nullopt;
    if (!j[key].is_string()) return std::nullopt;
    return j[key].get<std::string>();
  };
  const auto number_of = [&](const char* key) -> std::optional<double> {
    if (!j.contains(key) || j[key].is_null()) return std::nullopt;
    if (!j[key].is_number()) throw bad(key, "a number or null");
    return j[key].get<double>();
  };
  RunSummary s;
  for (const char* key : {"scenario", "method"})
    if (j.contains(key) && !j[key].is_string() && !j[key].is_null()) throw bad(key, "a string");
  s.scenario = text_of("scenario").value_or("");
  s.method = text_of("method").value_or("");
  // outputs.md uses "gps" both for the policy (a string) and for the fix figures (an object):
  // the policy is read from "gps_policy", else "gps" when a string, else "gps": {"policy": ...}.
  s.gps_policy = text_of("gps_policy").value_or(text_of("gps").value_or(""));
  if (s.gps_policy.empty() && j.contains("gps") && j["gps"].is_object() &&
      j["gps"].contains("policy") && j["gps"]["policy"].is_string())
    s.gps_policy = j["gps"]["policy"].get<std::string>();
  if (const auto seed = number_of("seed")) s.seed = static_cast<long long>(std::llround(*seed));
  s.ape_rmse_m = number_of("ape_rmse_m");
  s.duration_s = number_of("duration_s");
  s.distance_m = number_of("distance_m");
  if (const auto frames = number_of("frames")) s.frames = static_cast<long long>(std::llround(*frames));
  if (j.contains("failed") && !j["failed"].is_null()) {
    if (!j["failed"].is_boolean()) throw bad("failed", "true or false");
    s.failed = j["failed"].get<bool>();
  }
  if (j.contains("gps_thresholds") && !j["gps_thresholds"].is_null()) {
    const auto& g = j["gps_thresholds"];
    if (!g.is_object()) throw bad("gps_thresholds", "an object {\"t_min\": ..., \"t_max\": ...}");
    for (const auto& [key, target] : {std::pair<const char*, double*>{"t_min", &s.t_min},
                                      std::pair<const char*, double*>{"t_max", &s.t_max}}) {
      if (!g.contains(key)) continue;
      if (!g[key].is_number() || !(g[key].get<double>() > 0.0))
        throw bad(std::string("gps_thresholds.") + key, "a positive number");
      *target = g[key].get<double>();
    }
    if (!(s.t_min < s.t_max)) throw bad("gps_thresholds", "ordered with t_min < t_max");
  }
  return s;
}

std::vector<ScenePoint> read_scene_points(const std::filesystem::path& file) {
  require_file(file);
  PcdTable table;
  try {
    table = read_pcd(file);
  } catch (const std::exception& e) {
    throw RenderInputError(naming(file, e.what()));
  }
  std::array<std::size_t, 4> col{};
  const std::array<const char*, 4> names{"x", "y", "z", "label"};
  for (std::size_t k = 0; k < names.size(); ++k) {
    const auto it = std::find_if(table.fields.begin(), table.fields.end(),
                                 [&](const PcdField& f) { return f.name == names[k]; });
    if (it == table.fields.end())
      throw RenderInputError(file.string() + " has no field \"" + names[k] +
                             "\" (expected x y z label)");
    col[k] = static_cast<std::size_t>(it - table.fields.begin());
  }
  std::vector<ScenePoint> points;
  points.reserve(table.rows());
  for (std::size_t i = 0; i < table.rows(); ++i) {
    const double x = table.at(i, col[0]), y = table.at(i, col[1]), z = table.at(i, col[2]);
    const double label = table.at(i, col[3]);
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) continue;  // PCL's NaN rows
    if (label < 0.0 || label > 3.0 || label != std::floor(label))
      throw RenderInputError(file.string() + ": point " + std::to_string(i) + " has label " +
                             std::to_string(label) + " (expected 0, 1, 2 or 3)");
    points.push_back({Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y),
                                      static_cast<float>(z)),
                      static_cast<ScenePointLabel>(static_cast<int>(label))});
  }
  return points;
}

bool align_to_reference(const Trajectory& ref, Trajectory& est) {
  if (ref.empty() || est.empty()) return false;
  const eval::Association pairs =
      eval::associate(eval::stamps_of(ref), eval::stamps_of(est), eval::kEvoMaxTimeDiff);
  if (pairs.size() < 3) return false;
  const eval::AssociatedTrajectories matched = eval::apply_association(ref, est, pairs);
  try {
    const eval::Similarity T_ref_est = eval::align(matched.ref, matched.est, eval::Alignment::se3);
    est = eval::transformed(est, T_ref_est);
  } catch (const eval::DegenerateAlignment&) {
    return false;
  }
  return true;
}

OdometryMode mode_at(const std::vector<TimelineRow>& timeline, double t) {
  // Rows at t within a tenth of a millisecond count as "at" t (stamps written with rounding).
  const auto it = std::upper_bound(timeline.begin(), timeline.end(), t + 1e-4,
                                   [](double v, const TimelineRow& r) { return v < r.t; });
  if (it == timeline.begin()) return timeline.front().mode;
  return std::prev(it)->mode;
}

RunData load_run(const std::filesystem::path& rundir) {
  if (!std::filesystem::is_directory(rundir))
    throw RenderInputError("run folder " + rundir.string() + " does not exist");
  RunData run;
  run.dir = rundir;
  const std::filesystem::path scenario_file = rundir / "scenario.yaml";
  require_file(scenario_file);
  try {
    run.scenario = load_scenario(scenario_file);
  } catch (const std::exception& e) {
    throw RenderInputError(naming(scenario_file, e.what()));
  }
  run.groundtruth = read_trajectory(rundir / "groundtruth.tum");
  run.estimate = read_trajectory(rundir / "estimate.tum");
  if (std::filesystem::exists(rundir / "odometry.tum"))
    run.odometry = read_trajectory(rundir / "odometry.tum");
  run.timeline = read_timeline(rundir / "timeline.csv");
  run.summary = read_run_summary(rundir / "metrics.json");
  if (std::filesystem::exists(rundir / "gps.csv")) run.gps = read_gps_csv(rundir / "gps.csv");
  if (std::filesystem::exists(rundir / "scene_points.pcd"))
    run.scene_points = read_scene_points(rundir / "scene_points.pcd");
  if (run.summary.scenario.empty()) run.summary.scenario = run.scenario.name;
  if (run.summary.gps_policy.empty())
    run.summary.gps_policy = policy_from_folder_name(rundir, run.summary);
  run.estimate_aligned = align_to_reference(run.groundtruth, run.estimate);
  run.odometry_aligned = align_to_reference(run.groundtruth, run.odometry);
  run.estimate_modes.reserve(run.estimate.size());
  for (const auto& pose : run.estimate) run.estimate_modes.push_back(mode_at(run.timeline, pose.t));
  return run;
}

}  // namespace afrlio::tools
