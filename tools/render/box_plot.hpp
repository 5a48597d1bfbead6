#pragma once
// Box plots of a figure per group (APE per method / label), for `compare` and `montecarlo`:
// Tukey boxes (quartiles by linear interpolation, as numpy's default percentile; whiskers at the
// most extreme values within 1.5 IQR), the outliers beyond, the mean as a diamond and every value
// as a dot. Non-finite values (failed runs) are counted under the group's name, not drawn.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "tools/render/image.hpp"
#include "tools/render/plot.hpp"
#include "tools/render/render_options.hpp"

namespace afrlio::tools {

struct BoxStats {
  std::size_t count = 0;       // finite values
  std::size_t non_finite = 0;  // NaN / inf values left out
  double min = 0.0, q1 = 0.0, median = 0.0, q3 = 0.0, max = 0.0, mean = 0.0;
  double whisker_lo = 0.0, whisker_hi = 0.0;
  std::vector<double> outliers;
};

// The statistics of `values` (count 0 when none is finite).
BoxStats box_stats(const std::vector<double>& values);

struct BoxPlotOptions {
  std::string y_label = "APE RMSE [m]";
  ImageSize size{1600, 1000};
  int supersample = 2;
};

using BoxGroups = std::vector<std::pair<std::string, std::vector<double>>>;

// Where the boxes go: the plot area, the value axis (0 at the bottom for non-negative figures)
// and each group's centre column (groups in order, equal slots).
struct BoxPlotLayout {
  Rect area;
  Scale y;
  std::vector<double> centre_x;
  double half_width = 0.0;  // half a box's width, pixels
};
BoxPlotLayout box_plot_layout(const BoxGroups& groups, ImageSize size);

// The image; throws std::invalid_argument when `groups` is empty.
Image draw_box_plot(Renderer& renderer, const std::string& title, const BoxGroups& groups,
                    const BoxPlotOptions& options = {});

// Draws and writes the PNG to `path` (atomically). Creates its own GL context: do not call it
// while a Renderer is alive on the same thread (the context lock would wait forever).
void render_box_plot(const std::filesystem::path& path, const std::string& title,
                     const BoxGroups& groups, const BoxPlotOptions& options = {});

}  // namespace afrlio::tools
