// `afrlio run` twice on the same scenario and seed, with other engine threads and another run
// folder (whose path length moves the heap's layout): every output but the timing must be the
// same to the byte. (The pose graph's results once depended on the blocks' addresses:
// tunnel_gnss's estimate.tum took three values with the length of --out.)
#include <gtest/gtest.h>

#include <string>

#include "tests/shell_command.hpp"
#include "tests/temp_dir.hpp"
#include "tools/run/run_folder.hpp"

namespace afrlio::tools {
namespace {

using test_support::read_file;
using test_support::TempDir;

int run(const std::string& env, const std::filesystem::path& out) {
  return test_support::shell_status(env + " " + std::string(AFRLIO_BINARY) + " run " + AFRLIO_SOURCE_DIR +
                                    "/scenarios/tunnel_gnss.yaml --seed 15 --duration 40 --no-render --quiet --out " +
                                    out.string() + " > /dev/null 2>&1");
}

// The GPS outliers of the tunnel's portals, the gate, the sliding window, the covariance of the
// fused reference and the final smoothing all take part in the first 40 s.
TEST(RunDeterminism, SameSeedSameBytesWhateverTheThreadsAndTheFolder) {
  TempDir dir("determinism");
  const auto a = dir.path() / "a";
  const auto b = dir.path() / "a_run_folder_with_a_much_longer_name_than_the_first_one";
  ASSERT_EQ(run("AFRLIO_THREADS=1", a), 0);
  ASSERT_EQ(run("AFRLIO_THREADS=2", b), 0);
  ASSERT_TRUE(run_folder_complete(a) && run_folder_complete(b));
  for (const char* file : {"estimate.tum", "online.tum", "odometry.tum", "gps.csv", "timeline.csv"}) {
    const std::string x = read_file(a / file), y = read_file(b / file);
    EXPECT_FALSE(x.empty()) << file;
    EXPECT_TRUE(x == y) << file << " differs";
  }
}

}  // namespace
}  // namespace afrlio::tools
