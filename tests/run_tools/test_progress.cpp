// The batch progress display (tools/run/progress.hpp): durations, plain lines, the bar.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "tools/run/progress.hpp"

namespace afrlio::tools {
namespace {

std::string read_all(std::FILE* f) {
  std::rewind(f);
  std::string s;
  char buf[512];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  return s;
}

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(BatchProgress::format_duration(-1.0), "--");
  EXPECT_EQ(BatchProgress::format_duration(42.4), "42s");
  EXPECT_EQ(BatchProgress::format_duration(75.0), "1m15s");
  EXPECT_EQ(BatchProgress::format_duration(3725.0), "1h02m");
}

TEST(Progress, PlainLinesCountRunsAndFailures) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  BatchProgress p("montecarlo", 4, 1, false, f);
  EXPECT_LT(p.eta_s(), 0.0);  // nothing finished yet: no estimate
  p.finished(false, "afrlio/adaptive seed 2");
  EXPECT_GE(p.eta_s(), 0.0);
  p.finished(true, "afrlio/adaptive seed 3");
  p.close();
  const std::string text = read_all(f);
  std::fclose(f);
  EXPECT_NE(text.find("montecarlo: 2 / 4 runs (1 already complete), 0 failed"), std::string::npos)
      << text;
  EXPECT_NE(text.find("montecarlo: 3 / 4 runs (1 already complete), 1 failed"), std::string::npos)
      << text;
  EXPECT_NE(text.find("seed 3 FAILED"), std::string::npos) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos);
}

TEST(Progress, BarRedrawsInPlace) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  BatchProgress p("compare", 2, 0, true, f);
  p.tick(2);
  p.finished(false, "x");
  p.finished(false, "y");
  EXPECT_DOUBLE_EQ(p.eta_s(), 0.0);
  p.close();
  const std::string text = read_all(f);
  std::fclose(f);
  EXPECT_NE(text.find("\rcompare ["), std::string::npos) << text;
  EXPECT_NE(text.find("2/2 runs"), std::string::npos) << text;
  EXPECT_NE(text.find("[" + std::string(30, '#') + "]"), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
}

}  // namespace
}  // namespace afrlio::tools
