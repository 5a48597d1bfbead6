#include "tools/run/compare_table.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "tools/run/batch_summary.hpp"

namespace afrlio::tools {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string seeds_text(const std::vector<std::uint64_t>& seeds) {
  if (seeds.empty()) return "no seeds";
  if (seeds.size() == 1) return "seed " + std::to_string(seeds.front());
  return std::to_string(seeds.size()) + " seeds, " + std::to_string(seeds.front()) + ".." +
         std::to_string(seeds.back());
}

std::string mean_spread(const SampleSummary& s) {
  if (s.n == 0) return "n/a";
  std::string t = table_number(s.mean);
  if (s.n >= 2) t += " ± " + table_number(s.std);
  return t;
}

// "0.55 ± 0.02 / 0.114 ± 0.003 (1/5 failed)", or "failed (5/5)" when no run succeeded.
std::string cell(const std::vector<RunResult>& runs, bool bold) {
  const GroupCounts c = count_runs(runs);
  const SampleSummary ape = figure_summary(runs, "ape_rmse_m");
  const SampleSummary rpe = figure_summary(runs, "rpe_rmse_m");
  const std::size_t failed = c.diverged + c.crashed;
  const std::string ratio = std::to_string(failed) + "/" + std::to_string(c.runs);
  if (ape.n == 0) return "failed (" + ratio + ")";
  std::string t = mean_spread(ape) + " / " + mean_spread(rpe);
  if (bold) t = "**" + t + "**";
  if (failed) t += " (" + ratio + " failed)";
  return t;
}

void paper_table(std::ostringstream& md, const std::string& scenario,
                 const std::vector<RunResult>& all, const std::vector<CompareConfig>& configs,
                 bool gps_table) {
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_i = configs.size();
  for (std::size_t i = 0; i < configs.size(); ++i) {
    const SampleSummary s = figure_summary(runs_of(all, configs[i]), "ape_rmse_m");
    if (s.n > 0 && s.mean < best) best = s.mean, best_i = i;
  }
  md << "| |";
  for (const auto& c : configs) md << " " << column_title(c, gps_table) << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < configs.size(); ++i) md << "---|";
  md << "\n| " << scenario << " |";
  for (std::size_t i = 0; i < configs.size(); ++i)
    md << " " << cell(runs_of(all, configs[i]), i == best_i) << " |";
  md << "\n";
}

std::string ci_text(const SampleSummary& s) {
  if (s.n < 2) return "n/a";
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string&&.
  std::string t = "[";
  t += table_number(s.ci95_lo);
  t += ", ";
  t += table_number(s.ci95_hi);
  t += "]";
  return t;
}

}  // namespace

std::vector<CompareConfig> method_table_configs() {
  return {{"lio", "adaptive"}, {"rio", "adaptive"}, {"lrio", "adaptive"}, {"afrlio", "adaptive"}};
}

std::vector<CompareConfig> gps_table_configs() {
  return {{"afrlio", "constant"}, {"afrlio", "threshold"}, {"afrlio", "adaptive"},
          {"afrlio", "off"}};
}

std::vector<CompareConfig> compare_configs() {
  auto all = method_table_configs();
  for (const auto& c : gps_table_configs())
    if (c.gps != "adaptive") all.push_back(c);
  return all;
}

std::filesystem::path compare_run_folder(const std::filesystem::path& out, const CompareConfig& c,
                                         std::uint64_t seed) {
  return out / (c.method + "-" + c.gps) / std::to_string(seed);
}

std::vector<RunResult> runs_of(const std::vector<RunResult>& all, const CompareConfig& c) {
  std::vector<RunResult> out;
  for (const auto& r : all)
    if (r.spec.method == c.method && r.spec.gps == c.gps) out.push_back(r);
  return out;
}

std::string table_number(double v) {
  if (!std::isfinite(v)) return "n/a";
  const double a = std::abs(v);
  const int decimals = a >= 100 ? 0 : a >= 10 ? 1 : a >= 1 ? 2 : 3;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string column_title(const CompareConfig& c, bool gps_table) {
  if (gps_table) {
    if (c.gps == "constant") return "Constant-GPS";
    if (c.gps == "threshold") return "Threshold-GPS";
    if (c.gps == "adaptive") return "Adaptive-GPS";
    return "GPS off";
  }
  if (c.method == "lio") return "LIO";
  if (c.method == "rio") return "RIO";
  if (c.method == "lrio") return "LRIO";
  return "AF-RLIO";
}

std::string compare_markdown(const CompareHeader& h, const std::vector<RunResult>& all,
                             const std::vector<std::string>& images) {
  std::ostringstream md;
  md << "# afrlio compare: " << h.scenario << "\n\n"
     << seeds_text(h.seeds) << ", " << table_number(h.duration_s)
     << " s simulated per run. Cells: APE (m) / RPE (m), mean ± sample standard deviation over "
        "the runs that did not fail (a failed run: crashed, or the estimator diverged); lowest "
        "mean APE in bold.\n\n"
     << "## Methods (GPS adaptive)\n\n";
  paper_table(md, h.scenario, all, method_table_configs(), false);
  if (images.size() > 0 && !images[0].empty())
    md << "\n![APE per method](" << images[0] << ")\n";
  md << "\n## GPS policies (AF-RLIO)\n\n";
  paper_table(md, h.scenario, all, gps_table_configs(), true);
  if (images.size() > 1 && !images[1].empty())
    md << "\n![APE per GPS policy](" << images[1] << ")\n";
  md << "\n## Every configuration\n\n"
     << "| method | GPS | runs | failed | APE mean | APE std | APE median | APE p95 | APE 95% CI "
        "| RPE mean | RPE std | RPE median | RPE p95 | RPE 95% CI |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : compare_configs()) {
    const auto runs = runs_of(all, c);
    const GroupCounts n = count_runs(runs);
    md << "| " << c.method << " | " << c.gps << " | " << n.runs << " | " << n.diverged + n.crashed
       << " |";
    for (const char* key : {"ape_rmse_m", "rpe_rmse_m"}) {
      const SampleSummary s = figure_summary(runs, key);
      md << " " << table_number(s.n ? s.mean : kNaN) << " | "
         << table_number(s.n >= 2 ? s.std : kNaN) << " | " << table_number(s.n ? s.median : kNaN)
         << " | " << table_number(s.n ? s.p95 : kNaN) << " | " << ci_text(s) << " |";
    }
    md << "\n";
  }
  bool any_failure = false;
  for (const auto& r : all) any_failure |= r.failed();
  if (any_failure) {
    md << "\n## Failed runs\n\n";
    for (const auto& r : all)
      if (r.failed())
        md << "- " << r.spec.method << " / " << r.spec.gps << ", seed " << r.spec.seed << ": "
           << to_string(r.status) << ": " << r.reason << "\n";
  }
  return md.str();
}

nlohmann::json compare_json(const CompareHeader& h, const std::vector<RunResult>& all) {
  nlohmann::json configs = nlohmann::json::array();
  for (const auto& c : compare_configs()) {
    nlohmann::json j = group_json(runs_of(all, c));
    j["method"] = c.method;
    j["gps"] = c.gps;
    configs.push_back(j);
  }
  auto names = [](const std::vector<CompareConfig>& cs) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& c : cs) a.push_back(c.method + "-" + c.gps);
    return a;
  };
  return {{"scenario", h.scenario},
          {"seeds", h.seeds},
          {"duration_s", h.duration_s},
          {"statistics", statistics_conventions()},
          {"configurations", configs},
          {"tables", {{"methods", names(method_table_configs())},
                      {"gps_policies", names(gps_table_configs())}}}};
}

}  // namespace afrlio::tools
