#pragma once
// `afrlio compare`: the configurations it runs and the tables it writes (compare.md,
// compare.json). Shaped like the paper's tables: one column per method (all with the adaptive
// GPS), then one per GPS policy (all with AF-RLIO), each cell "APE / RPE" in metres, the mean over
// the runs that did not fail -+ their sample standard deviation, the lowest mean APE in bold.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/run/run_batch.hpp"

namespace afrlio::tools {

struct CompareConfig {
  std::string method, gps;
};

// lio, rio, lrio, afrlio with GPS adaptive; then afrlio with constant, threshold, off (afrlio +
// adaptive is run once and appears in both tables).
std::vector<CompareConfig> compare_configs();
// The configurations of each table, in column order.
std::vector<CompareConfig> method_table_configs();
std::vector<CompareConfig> gps_table_configs();

// DIR/<method>-<gps>/<seed>/.
std::filesystem::path compare_run_folder(const std::filesystem::path& out, const CompareConfig& c,
                                         std::uint64_t seed);

// The runs of one configuration among a batch's results.
std::vector<RunResult> runs_of(const std::vector<RunResult>& all, const CompareConfig& c);

struct CompareHeader {
  std::string scenario;
  std::vector<std::uint64_t> seeds;
  double duration_s = 0.0;
};

// compare.md: the two paper-shaped tables, then one row per configuration with the full
// statistics, and the box plots beside them when `images` name them (empty: none).
std::string compare_markdown(const CompareHeader& header, const std::vector<RunResult>& all,
                             const std::vector<std::string>& images);

// compare.json: {"scenario", "seeds", "duration_s", "statistics", "configurations": [{"method",
// "gps", group_json...}], "tables": {"methods": [...], "gps_policies": [...]}}.
nlohmann::json compare_json(const CompareHeader& header, const std::vector<RunResult>& all);

// A figure for a table: three significant digits, no exponent ("12.8", "0.141"); "n/a" if NaN.
std::string table_number(double value);

// The paper's name of a column ("FAST-LIO2-like LIO", "AF-RLIO", "Adaptive-GPS" ...).
std::string column_title(const CompareConfig& c, bool gps_table);

}  // namespace afrlio::tools
