// End to end: the built `afrlio eval` on hand-made TUM files, its JSON, its table, its help, and
// exit status 2 with a one-line "file:line" message on every malformed input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/shell_command.hpp"
#include "tests/temp_dir.hpp"

namespace {

using afrlio::test_support::TempDir;

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

using afrlio::test_support::read_file;

CliRun afrlio(const TempDir& dir, const std::string& args) {
  const auto out = dir.path() / "stdout.txt";
  const auto err = dir.path() / "stderr.txt";
  const std::string command = std::string("\"") + AFRLIO_BINARY + "\" " + args + " > \"" +
                              out.string() + "\" 2> \"" + err.string() + "\" < /dev/null";
  CliRun run;
  run.exit_code = afrlio::test_support::shell_status(command);
  run.out = read_file(out);
  run.err = read_file(err);
  return run;
}

// One TUM line, 17 significant digits.
std::string line(double t, double x, double y, double z, double qx = 0, double qy = 0,
                 double qz = 0, double qw = 1) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", t, x, y,
                z, qx, qy, qz, qw);
  return buffer;
}

// n poses at 10 Hz, position f(k).
std::string tum(int n, const std::function<std::string(int)>& f) {
  std::string text = "# t tx ty tz qx qy qz qw\n";
  for (int k = 0; k < n; ++k) text += f(k);
  return text;
}

std::string q(const std::string& path) { return "\"" + path + "\""; }

TEST(EvalCli, JsonForAConstantOffsetWithoutAlignment) {
  TempDir dir;
  const auto gt = dir.write("gt.tum", tum(31, [](int k) { return line(0.1 * k, 0.25 * k, 0, 0); }));
  const auto est =
      dir.write("est.tum", tum(31, [](int k) { return line(0.1 * k, 0.25 * k + 3, 4, 0); }));
  const CliRun r =
      afrlio(dir, "eval " + q(gt) + " " + q(est) + " --align none --delta 1 --delta-unit f --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 2u);
  for (const char* key : {"rmse", "mean", "median", "std", "min", "max"}) {
    EXPECT_NEAR(j["ape"][key].get<double>(), std::string(key) == "std" ? 0.0 : 5.0, 1e-12) << key;
    EXPECT_NEAR(j["rpe"][key].get<double>(), 0.0, 1e-12) << key;
  }
  EXPECT_EQ(j["ape"].size(), 7u);
  EXPECT_EQ(j["ape"]["pairs"].get<int>(), 31);
  EXPECT_EQ(j["rpe"]["pairs"].get<int>(), 30);
}

TEST(EvalCli, JsonForMetrePairsOnTheEstimate) {
  // Reference steps 0.25 m, estimate 0.375 m: 9 pairs of 1.125 m vs 0.75 m (hand count in
  // test_ape_rpe.cpp), error 0.375 m each.
  TempDir dir;
  const auto gt = dir.write("gt.tum", tum(31, [](int k) { return line(0.1 * k, 0.25 * k, 0, 0); }));
  const auto est =
      dir.write("est.tum", tum(31, [](int k) { return line(0.1 * k, 0.375 * k, 0, 0); }));
  const CliRun r = afrlio(dir, "eval " + q(gt) + " " + q(est) + " --align none --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["rpe"]["pairs"].get<int>(), 9);
  EXPECT_DOUBLE_EQ(j["rpe"]["rmse"].get<double>(), 0.375);
  EXPECT_DOUBLE_EQ(j["ape"]["max"].get<double>(), 3.75);
}

TEST(EvalCli, DefaultsAlignSe3AndPrintATable) {
  // A helix moved rigidly: APE 0 after the default SE(3) alignment.
  TempDir dir;
  const auto helix = [](double dx) {
    return [dx](int k) {
      const double s = 0.1 * k;
      return line(s, std::cos(s) + dx, std::sin(s) - 2 * dx, 0.2 * s);
    };
  };
  const auto gt = dir.write("gt.tum", tum(100, helix(0)));
  const auto est = dir.write("est.tum", tum(100, helix(10)));
  const CliRun json = afrlio(dir, "eval " + q(gt) + " " + q(est) + " --json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  EXPECT_LT(j["ape"]["max"].get<double>(), 1e-9);
  EXPECT_EQ(j["ape"]["pairs"].get<int>(), 100);
  const CliRun table = afrlio(dir, "eval " + q(gt) + " " + q(est));
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("APE"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("SE(3) Umeyama alignment"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("RPE"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("rmse"), std::string::npos) << table.out;
  EXPECT_TRUE(table.err.empty()) << table.err;
}

TEST(EvalCli, HelpDocumentsTheDefaults) {
  TempDir dir;
  const CliRun r = afrlio(dir, "eval --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--align"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("=se3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--delta-unit"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("=m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("=1"), std::string::npos) << r.out;
}

// Runs eval on (gt, est) and expects exit 2 with one line on stderr containing `expected`.
void expect_bad_input(const std::string& gt_text, const std::string& est_text,
                      const std::string& expected, const std::string& extra = "") {
  TempDir dir;
  const auto gt = dir.write("gt.tum", gt_text);
  const auto est = dir.write("est.tum", est_text);
  const CliRun r = afrlio(dir, "eval " + q(gt) + " " + q(est) + " --json " + extra);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  std::string want = expected;
  for (const char* name : {"GT", "EST"}) {
    const auto at = want.find(name);
    if (at != std::string::npos) {
      want.replace(at, std::string(name).size(), (std::string(name) == "GT" ? gt : est).string());
    }
  }
  EXPECT_NE(r.err.find(want), std::string::npos) << "stderr: " << r.err << "\nwanted: " << want;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

const std::string kGood = tum(20, [](int k) {
  const double s = 0.1 * k;
  return line(s, std::cos(s), std::sin(s), 0.1 * s * s);
});

TEST(EvalCli, BadLinesExitTwoWithFileAndLine) {
  // Line 1 is the "# t ..." comment, so pose k is on line k + 2.
  expect_bad_input(kGood, kGood + "5 1 2 3 0 0 0\n", "EST:22:");         // 7 columns
  expect_bad_input(kGood, kGood + "5 1 2 3 0 0 0 1 9\n", "EST:22:");     // 9 columns
  expect_bad_input(kGood + "5 1 two 3 0 0 0 1\n", kGood, "GT:22:");      // not a number
  expect_bad_input("# c\n0 nan 0 0 0 0 0 1\n" + kGood, kGood, "GT:2:");  // non-finite
  expect_bad_input(kGood, "\n\n\n0 0 0 0 0 0 0 0\n", "EST:4:");          // zero quaternion
  expect_bad_input(kGood, kGood + "5  1 2 3 0 0 0 1\n", "EST:22:");      // double space
}

TEST(EvalCli, UnusableFilesExitTwo) {
  TempDir dir;
  const auto gt = dir.write("gt.tum", kGood);
  const auto missing = dir.path() / "missing.tum";
  const CliRun r = afrlio(dir, "eval " + q(gt) + " " + q(missing.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(missing.string()), std::string::npos) << r.err;

  expect_bad_input(kGood, "# nothing\n", "EST holds no pose");
  // Stamps 100 s apart: nothing associates; the message names both files.
  const std::string late = tum(20, [](int k) { return line(100 + 0.1 * k, k, 0, 0); });
  expect_bad_input(kGood, late, "only 0 poses of EST");
  expect_bad_input(kGood, late, "GT");
  // The whole path is ~2 m: no pair 1000 m apart.
  expect_bad_input(kGood, kGood, "no RPE pair", "--delta 1000");
  expect_bad_input(kGood, kGood, "whole number", "--delta 1.5 --delta-unit f");
  // A straight line cannot be aligned in SE(3).
  const std::string straight = tum(20, [](int k) { return line(0.1 * k, k, 0, 0); });
  expect_bad_input(straight, straight, "one line");
}

TEST(EvalCli, UsageErrorsExitTwo) {
  TempDir dir;
  const auto gt = dir.write("gt.tum", kGood);
  EXPECT_EQ(afrlio(dir, "eval " + q(gt) + " " + q(gt) + " --align yaw").exit_code, 2);
  EXPECT_EQ(afrlio(dir, "eval " + q(gt) + " " + q(gt) + " --delta-unit s").exit_code, 2);
  EXPECT_EQ(afrlio(dir, "eval " + q(gt)).exit_code, 2);
}

}  // namespace
