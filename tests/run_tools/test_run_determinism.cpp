// `afrlio run` twice on the same scenario and seed, with other engine threads and another run
// folder (whose path length moves the heap's layout): every output but the timing must be the
// same to the byte. (The pose graph's results once depended on the blocks' addresses:
// tunnel_gnss's estimate.tum took three values with the length of --out.)
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/run_tools/temp_dir.hpp"
#include "tools/run/run_folder.hpp"

namespace afrlio::tools {
namespace {

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int run(const std::string& env, const std::filesystem::path& out) {
  const std::string cmd = env + " " + std::string(AFRLIO_BINARY) + " run " + AFRLIO_SOURCE_DIR +
                          "/scenarios/tunnel_gnss.yaml --seed 15 --duration 40 --no-render --quiet --out " +
                          out.string() + " > /dev/null 2>&1";
  const int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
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
    const std::string x = slurp(a / file), y = slurp(b / file);
    EXPECT_FALSE(x.empty()) << file;
    EXPECT_TRUE(x == y) << file << " differs";
  }
}

}  // namespace
}  // namespace afrlio::tools
