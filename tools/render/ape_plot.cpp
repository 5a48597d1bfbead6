#include "tools/render/ape_plot.hpp"

#include "tools/render/box_plot.hpp"

namespace afrlio::tools {

void render_ape_boxplot(const std::vector<std::pair<std::string, std::vector<double>>>& groups,
                        const std::string& title, const std::filesystem::path& png) {
  BoxPlotOptions options;
  options.y_label = "APE RMSE [m]";
  render_box_plot(png, title, groups, options);
}

}  // namespace afrlio::tools
