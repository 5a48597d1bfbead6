// Reading run folders: by column name, with clear errors naming the file for every defect.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "tests/render/run_folder.hpp"
#include "tools/io/pcd.hpp"
#include "tools/render/csv_table.hpp"
#include "tools/render/font.hpp"
#include "tools/render/render_run.hpp"
#include "tools/render/run_data.hpp"

namespace afrlio::tests {
namespace {

// Runs `f` and returns the RenderInputError's message ("" when nothing was thrown).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const tools::RenderInputError& e) {
    return e.what();
  }
  return "";
}

TEST(RenderInputs, ReadsTheSyntheticFolder) {
  TempDir folder("inputs");
  const SyntheticTruth truth = write_run_folder(folder.path());
  const tools::RunData run = tools::load_run(folder.path());
  EXPECT_EQ(run.scenario.name, "synthetic_render");
  ASSERT_EQ(run.estimate.size(), 1000u);
  ASSERT_EQ(run.timeline.size(), 1000u);
  EXPECT_EQ(run.estimate_modes, truth.modes);
  EXPECT_EQ(run.summary.method, "afrlio");
  EXPECT_EQ(run.summary.gps_policy, "adaptive");
  ASSERT_TRUE(run.summary.ape_rmse_m.has_value());
  EXPECT_DOUBLE_EQ(*run.summary.ape_rmse_m, 0.3);
  EXPECT_DOUBLE_EQ(run.summary.t_max, 22.46);
  ASSERT_TRUE(run.scene_points.has_value());
  EXPECT_EQ(run.scene_points->size(), 1000u * 40u + 400u + 300u + 60u + 40u);
  EXPECT_FALSE(run.gps.empty());
  // "nan" and empty cells are NaN; the extra column is ignored.
  EXPECT_TRUE(std::isnan(run.timeline[1].gps_lambda));  // odd frames have no fix
  EXPECT_EQ(run.timeline[1].gps_class, tools::GpsClass::kNone);
  EXPECT_TRUE(run.timeline[450].gt_lidar_degraded);
}

TEST(RenderInputs, ColumnsAreFoundByNameInAnyOrder) {
  const tools::CsvTable t = tools::CsvTable::parse("b, a ,c\n1,2,3\n\n4,,nan\n", "x.csv");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.require("a"), 1u);
  EXPECT_DOUBLE_EQ(t.number(0, t.require("a")), 2.0);
  EXPECT_TRUE(std::isnan(t.number(1, t.require("a"))));
  EXPECT_TRUE(std::isnan(t.number(1, t.require("c"))));
  EXPECT_FALSE(t.column("d").has_value());
}

TEST(RenderInputs, EveryDefectNamesItsFile) {
  TempDir folder("defects");
  write_run_folder(folder.path());
  const auto& dir = folder.path();
  EXPECT_NE(error_of([&] { tools::load_run(dir / "nope"); }).find("does not exist"), std::string::npos);

  const auto expect_named = [&](const std::string& file, const std::string& content,
                                const std::string& fragment) {
    const std::filesystem::path f = dir / file;
    const std::string saved = [&] {
      std::ifstream in(f, std::ios::binary);
      return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }();
    write_file(f, content);
    const std::string msg = error_of([&] { tools::render_run(dir); });
    EXPECT_NE(msg.find(file), std::string::npos) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
    write_file(f, saved);
  };
  expect_named("timeline.csv", "t,mode,gt_lidar_degraded,position_error,gps_lambda,gps_weight,gps_class\n"
                               "0,lidar,0,0.1,,,none\n0.1,sonar,0,0.1,,,none\n",
               "timeline.csv:3: column \"mode\" has \"sonar\"");
  expect_named("timeline.csv", "t,mode\n0,lidar\n", "no column \"gt_lidar_degraded\"");
  expect_named("timeline.csv", "t,mode,gt_lidar_degraded,position_error,gps_lambda,gps_weight,gps_class\n"
                               "0,lidar,0,abc,,,none\n",
               "column \"position_error\" has \"abc\"");
  expect_named("timeline.csv", "t,mode,gt_lidar_degraded,position_error,gps_lambda,gps_weight,gps_class\n"
                               "0,lidar,0\n",
               "3 cells where the header has 7");
  expect_named("gps.csv", "t,x,y,z,class,weight,lambda,outlier_gt\n1,2,3,4,weird,1,1,0\n", "weird");
  expect_named("gps.csv", "t,x,y,z,class,weight,lambda,outlier_gt\n1,2,3,4,normal,1.5,1,0\n", "[0, 1]");
  expect_named("metrics.json", "{\"scenario\": 3", "not valid JSON");
  expect_named("metrics.json", "{\"ape_rmse_m\": \"big\"}", "ape_rmse_m");
  expect_named("metrics.json", "{\"gps_thresholds\": {\"t_min\": 30, \"t_max\": 20}}", "t_min < t_max");
  expect_named("estimate.tum", "0 1 2 3 0 0 0 1\nnot a pose\n", "estimate.tum:2");
  expect_named("scenario.yaml", "name: x\n", "scenario.yaml");

  std::filesystem::remove(dir / "groundtruth.tum");
  const std::string missing = error_of([&] { tools::render_run(dir); });
  EXPECT_NE(missing.find("groundtruth.tum is missing"), std::string::npos) << missing;
}

TEST(RenderInputs, SceneLabelsMustBeKnown) {
  TempDir folder("labels");
  tools::PcdTable pcd;
  pcd.fields = {{"x", tools::PcdType::kF32}, {"y", tools::PcdType::kF32},
                {"z", tools::PcdType::kF32}, {"label", tools::PcdType::kU8}};
  pcd.values = {0, 0, 0, 1, 1, 1, 1, 7};
  tools::write_pcd(folder.path() / "p.pcd", pcd);
  const std::string msg = error_of([&] { tools::read_scene_points(folder.path() / "p.pcd"); });
  EXPECT_NE(msg.find("label 7"), std::string::npos) << msg;
  pcd.fields[3].name = "intensity";
  tools::write_pcd(folder.path() / "q.pcd", pcd);
  EXPECT_NE(error_of([&] { tools::read_scene_points(folder.path() / "q.pcd"); }).find("no field \"label\""),
            std::string::npos);
}

TEST(RenderInputs, OptionalFilesMayBeAbsent) {
  TempDir folder("optional");
  write_run_folder(folder.path());
  for (const char* f : {"gps.csv", "odometry.tum", "scene_points.pcd"}) std::filesystem::remove(folder.path() / f);
  const auto written = tools::render_run(folder.path());
  ASSERT_EQ(written.size(), 3u);
  for (const auto& w : written) EXPECT_TRUE(std::filesystem::is_regular_file(w.file));
}

TEST(RenderInputs, GpsPolicyIsReadFromEitherKey) {
  TempDir folder("policy");
  write_file(folder.path() / "m.json", "{\"gps\": {\"policy\": \"threshold\", \"fixes\": 3}}");
  EXPECT_EQ(tools::read_run_summary(folder.path() / "m.json").gps_policy, "threshold");
  write_file(folder.path() / "m.json", "{\"gps_policy\": \"constant\", \"gps\": {\"fixes\": 3}}");
  EXPECT_EQ(tools::read_run_summary(folder.path() / "m.json").gps_policy, "constant");
  write_file(folder.path() / "m.json", "{\"gps\": \"off\"}");
  const tools::RunSummary s = tools::read_run_summary(folder.path() / "m.json");
  EXPECT_EQ(s.gps_policy, "off");
  EXPECT_DOUBLE_EQ(s.t_min, 12.59);  // the paper's thresholds by default
  EXPECT_DOUBLE_EQ(s.t_max, 22.46);
}

TEST(RenderInputs, AMissingFontIsAClearError) {
  TempDir folder("font");
  write_run_folder(folder.path());
  const char* previous = std::getenv("AFRLIO_FONT");
  const std::string saved = previous ? previous : "";
  ::setenv("AFRLIO_FONT", "/nonexistent/Font.ttf", 1);
  try {
    tools::render_run(folder.path());
    ADD_FAILURE() << "rendered without a font";
  } catch (const tools::FontError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/Font.ttf"), std::string::npos) << e.what();
  }
  if (previous) ::setenv("AFRLIO_FONT", saved.c_str(), 1);
  else ::unsetenv("AFRLIO_FONT");
  EXPECT_NO_THROW(tools::find_font(tools::FontWeight::kRegular));
}

TEST(RenderInputs, ModeAtIsAStepFunctionOfTime) {
  std::vector<tools::TimelineRow> rows(3);
  rows[0].t = 0.0;
  rows[1].t = 1.0;
  rows[1].mode = tools::OdometryMode::kRadar;
  rows[2].t = 2.0;
  EXPECT_EQ(tools::mode_at(rows, -5.0), tools::OdometryMode::kLidar);
  EXPECT_EQ(tools::mode_at(rows, 0.99), tools::OdometryMode::kLidar);
  EXPECT_EQ(tools::mode_at(rows, 1.0), tools::OdometryMode::kRadar);
  EXPECT_EQ(tools::mode_at(rows, 1.99999), tools::OdometryMode::kLidar);  // within 0.1 ms of 2.0
  EXPECT_EQ(tools::mode_at(rows, 1.5), tools::OdometryMode::kRadar);
}

}  // namespace
}  // namespace afrlio::tests
