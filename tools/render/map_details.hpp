#pragma once
// The map panels of trajectory.png. A scene much longer than it is wide (a 1.8 km drive through a
// tunnel) fills a square map as a thin line in an empty field, and at that scale nothing of what
// happened near the road can be seen. Such a scene gets the overview as a strip along its long
// side and, in the room the strip leaves, up to two zoomed views of what matters most, the first
// two of: where the estimate is farthest from the ground truth (0.2 m or more), where most GNSS
// fixes were rejected, where the odometry first switched to radar mode. Each is outlined and
// lettered on the overview.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "tools/render/map_view.hpp"
#include "tools/render/run_data.hpp"

namespace afrlio::tools {

struct MapDetail {
  MapView view;         // its panel and transform
  char letter = 'A';    // its mark on the overview
  std::string caption;  // what it shows, e.g. "A  largest error: 0.35 m at 97.2 s"
};

struct MapPanels {
  MapView overview;
  std::vector<MapDetail> details;  // empty for a compact scene (the overview is the whole panel)
};

// The overview switches to a strip when the content, fitted to the panel, would leave more than
// two thirds of it empty across its short side.
constexpr double kStripAspectFactor = 3.0;

// Lays out `panel` for `content` (the world box the overview must show). The details' points of
// interest come from the run as drawn (estimate aligned, fixes classified). Deterministic in its
// inputs.
MapPanels layout_map_panels(const Eigen::AlignedBox2d& content, const Rect& panel, const RunData& run);

}  // namespace afrlio::tools
