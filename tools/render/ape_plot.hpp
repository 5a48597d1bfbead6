#pragma once
// The APE box plot that `afrlio compare` and `afrlio montecarlo` write beside their tables: one
// box per method (or label) of its runs' APE RMSE values, in metres (box_plot.hpp draws it).
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace afrlio::tools {

// Writes `png` (1600 x 1000, atomically): groups in the given order, each a name and its runs'
// ape_rmse_m values; a non-finite value (a failed run) is counted under the name, not drawn.
// Throws std::invalid_argument when `groups` is empty, std::runtime_error when OSMesa or the
// write fails, FontError when no font is installed. Renders one image at a time per process
// (waits for any other render to finish); do not call it while a Renderer is alive on the same
// thread.
void render_ape_boxplot(const std::vector<std::pair<std::string, std::vector<double>>>& groups,
                        const std::string& title, const std::filesystem::path& png);

}  // namespace afrlio::tools
