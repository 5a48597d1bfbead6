#pragma once
// timeline.png: over the run's time, a strip for the odometry mode and one for the simulator's
// degraded-LiDAR intervals, then three panels on one time axis: the position error (with the
// radar-mode and degraded intervals as bands), the GNSS chi-square test statistic on a log scale
// with the T_min and T_max thresholds, and the GNSS weight.
#include "tools/render/image.hpp"
#include "tools/render/plot.hpp"
#include "tools/render/render_options.hpp"
#include "tools/render/run_data.hpp"

namespace afrlio::tools {

struct TimelineLayout {
  Rect mode_strip, degraded_strip, error_panel, lambda_panel, weight_panel;
  Scale time;    // seconds to image x, shared by every panel
  Scale error;   // metres to image y in error_panel
  Scale lambda;  // test statistic to image y in lambda_panel (log10)
  Scale weight;  // weight to image y in weight_panel
};

TimelineLayout timeline_layout(const RunData& run, ImageSize size);

Image draw_timeline_image(Renderer& renderer, const RunData& run, const RenderOptions& options);

}  // namespace afrlio::tools
