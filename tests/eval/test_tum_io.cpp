// TUM reading (strict, evo's rules plus finiteness) and writing (single spaces, round trip).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "tests/temp_dir.hpp"
#include "tools/io/tum.hpp"

namespace afrlio::tools {
namespace {

Trajectory parse(const std::string& text) {
  std::istringstream in(text);
  return parse_tum(in, "traj.tum");
}

// The error raised by `text`, with its line.
TumFormatError error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const TumFormatError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return TumFormatError("", 0, "");
}

const std::string kGood = "0 1 2 3 0 0 0 1\n";

TEST(TumRead, ReadsValuesSkipsCommentsAndBlankLines) {
  const Trajectory t = parse(
      "# timestamp tx ty tz qx qy qz qw\n"
      "\n"
      "1.5 1 -2 3.25 0 0 0 1\r\n"
      "   \n"
      "#another comment\n"
      "2.5 +4 5e-1 -6E2 0 0 1 0\n");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].t, 1.5);
  EXPECT_EQ(t[0].p_world_body, Eigen::Vector3d(1, -2, 3.25));
  EXPECT_EQ(t[1].t, 2.5);
  EXPECT_EQ(t[1].p_world_body, Eigen::Vector3d(4, 0.5, -600));
  // TUM order qx qy qz qw: (0 0 1 0) is a half turn about z.
  EXPECT_EQ(t[1].q_world_body.z(), 1.0);
  EXPECT_EQ(t[1].q_world_body.w(), 0.0);
}

TEST(TumRead, NormalisesQuaternions) {
  const Trajectory t = parse("0 0 0 0 0 0 3 4\n");
  EXPECT_NEAR(t[0].q_world_body.norm(), 1.0, 1e-15);
  EXPECT_NEAR(t[0].q_world_body.z(), 0.6, 1e-15);
  EXPECT_NEAR(t[0].q_world_body.w(), 0.8, 1e-15);
}

TEST(TumRead, LineNumbersAreOneBasedAndCountCommentsAndBlanks) {
  const TumFormatError e = error_of("# header\n\n" + kGood + "1 2 3 4 0 0 0\n");
  EXPECT_EQ(e.line(), 4u);
  EXPECT_EQ(e.file(), "traj.tum");
  EXPECT_NE(std::string(e.what()).find("traj.tum:4:"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("found 7"), std::string::npos) << e.what();
}

TEST(TumRead, RejectsWrongColumnCounts) {
  EXPECT_EQ(error_of(kGood + "1 2 3 4 5 0 0 0 1\n").line(), 2u);
  EXPECT_EQ(error_of("1\n").line(), 1u);
}

TEST(TumRead, RejectsAnythingButSingleSpaces) {
  // Like evo's csv reader with a " " delimiter: these give an empty field.
  EXPECT_EQ(error_of("0 1  2 3 0 0 0 1\n").line(), 1u);  // two spaces (9 fields)
  EXPECT_EQ(error_of("0 1 2 3 0 0 0 1 \n").line(), 1u);  // trailing space
  EXPECT_EQ(error_of(" 0 1 2 3 0 0 0 1\n").line(), 1u);  // leading space
  EXPECT_EQ(error_of("0\t1 2 3 0 0 0 1\n").line(), 1u);  // tab: 7 fields, one not a number
  EXPECT_EQ(error_of("0,1,2,3,0,0,0,1\n").line(), 1u);
}

TEST(TumRead, RejectsValuesThatAreNotFiniteNumbers) {
  for (const std::string bad :
       {"x", "1.2.3", "nan", "inf", "-inf", "1e400", "0x10", "+-1", "1,5"}) {
    const TumFormatError e = error_of(kGood + "2 " + bad + " 0 0 0 0 0 1\n");
    EXPECT_EQ(e.line(), 2u) << bad;
    EXPECT_NE(std::string(e.what()).find("column 2 (tx)"), std::string::npos) << e.what();
  }
  EXPECT_EQ(error_of("nan 0 0 0 0 0 0 1\n").line(), 1u);
}

TEST(TumRead, RejectsZeroQuaternion) {
  const TumFormatError e = error_of(kGood + kGood + "3 0 0 0 0 0 0 0\n");
  EXPECT_EQ(e.line(), 3u);
  EXPECT_NE(std::string(e.what()).find("zero norm"), std::string::npos) << e.what();
  EXPECT_EQ(error_of("3 0 0 0 1e-9 0 0 0\n").line(), 1u);  // |q|^2 = 1e-18 < 4 eps
}

TEST(TumRead, RejectsFilesWithoutPoses) {
  EXPECT_EQ(error_of("").line(), 0u);
  EXPECT_EQ(error_of("# only a comment\n\n").line(), 0u);
}

TEST(TumRead, MissingFileNamesTheFile) {
  afrlio::test_support::TempDir dir;
  const auto missing = dir.path() / "nope.tum";
  try {
    read_tum(missing);
    FAIL() << "no error";
  } catch (const TumFormatError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_tum(dir.path()), TumFormatError);  // a folder
}

TEST(TumWrite, SingleSpacesEightFieldsOrderXyzw) {
  StampedPose p;
  p.t = 12.5;
  p.p_world_body = Eigen::Vector3d(1, -0.25, 3);
  p.q_world_body = Eigen::Quaterniond(0.5, -0.5, 0.5, -0.5);  // w x y z
  EXPECT_EQ(format_tum_line(p), "12.5 1 -0.25 3 -0.5 0.5 -0.5 0.5");
}

TEST(TumWrite, RoundTripsEveryBit) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Trajectory in;
  for (int k = 0; k < 500; ++k) {
    StampedPose p;
    p.t = 1.7e9 + k * 0.1 + u(rng) * 1e-3;  // unix-time stamps need 17 digits
    p.p_world_body = Eigen::Vector3d(u(rng) * 1e5, u(rng) * 1e-7, std::ldexp(u(rng), -1000));
    p.q_world_body = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    in.push_back(p);
  }
  afrlio::test_support::TempDir dir;
  const auto file = dir.path() / "out.tum";
  write_tum(file, in);
  const Trajectory out = read_tum(file);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t k = 0; k < in.size(); ++k) {
    EXPECT_EQ(out[k].t, in[k].t);
    EXPECT_EQ(out[k].p_world_body, in[k].p_world_body);
    // The reader normalises again: equal to the last bit or one rounding away.
    EXPECT_LT((out[k].q_world_body.coeffs() - in[k].q_world_body.coeffs()).norm(), 1e-15);
  }
  // Nothing but the file is left in the folder (the temporary file was renamed).
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            1);
}

TEST(TumWrite, RejectsNonFiniteValues) {
  StampedPose p;
  p.p_world_body.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(format_tum_line(p), std::invalid_argument);
  p.p_world_body.y() = 0.0;
  p.t = std::numeric_limits<double>::infinity();
  EXPECT_THROW(format_tum_line(p), std::invalid_argument);
}

TEST(TumWrite, UnwritableFolderThrows) {
  afrlio::test_support::TempDir dir;
  EXPECT_THROW(write_tum(dir.path() / "missing-folder" / "x.tum", Trajectory(1)),
               std::runtime_error);
}

}  // namespace
}  // namespace afrlio::tools
