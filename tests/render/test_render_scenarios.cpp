// Every scenario of the library renders (boxes, meshes, tunnels with features, smoke, actors),
// with the ground truth where its poses project.
#include <gtest/gtest.h>

#include "tests/render/pixels.hpp"
#include "tests/render/run_folder.hpp"
#include "tools/render/palette.hpp"
#include "tools/render/png_io.hpp"
#include "tools/render/render_run.hpp"
#include "tools/render/trajectory_image.hpp"

namespace afrlio::tests {
namespace {

class EveryScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScenario, Renders) {
  TempDir folder("scenario-" + GetParam());
  const auto truth = write_run_folder_for_scenario(
      folder.path(), std::filesystem::path(AFRLIO_SOURCE_DIR) / "scenarios" / (GetParam() + ".yaml"));
  const auto written = tools::render_run(folder.path());
  ASSERT_EQ(written.size(), 3u);
  const tools::Image img = tools::read_png(folder.path() / "trajectory.png");
  const auto layout = tools::trajectory_layout(tools::load_run(folder.path()), {});
  int missing = 0;
  for (std::size_t i = 0; i < truth.groundtruth.size(); i += 7)
    if (!colour_near(img, layout.view.to_pixel(truth.groundtruth[i].p_world_body.head<2>()), 5.0,
                     tools::palette::kGroundTruth))
      ++missing;
  EXPECT_EQ(missing, 0);
}

std::vector<std::string> scenario_names() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(AFRLIO_SOURCE_DIR) / "scenarios"))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Library, EveryScenario, ::testing::ValuesIn(scenario_names()),
                         [](const auto& param_info) {
                           std::string n = param_info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
}  // namespace afrlio::tests
