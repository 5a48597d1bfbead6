#pragma once
// trajectory.png: the world from above (ground, buildings, poles, meshes' footprints, tunnels,
// smoke shaded by its optical depth, actors' paths), the GNSS fixes coloured by class with the
// rejected ones crossed, the ground truth (wide, dark) under the estimate coloured by odometry
// mode, a legend, a scale bar and a title (scenario, method, GPS policy, APE); for a long, thin
// scene an overview strip and zoomed details (map_details.hpp).
#include <vector>

#include <Eigen/Geometry>

#include "tools/render/image.hpp"
#include "tools/render/map_details.hpp"
#include "tools/render/map_view.hpp"
#include "tools/render/render_options.hpp"
#include "tools/render/run_data.hpp"

namespace afrlio::tools {

struct TrajectoryLayout {
  MapView view;                 // the map panel (the overview) and its world-to-pixel transform
  std::vector<MapDetail> details;  // zoomed views of a long, thin scene (map_details.hpp)
  Rect legend;                  // the side panel (legend and figures)
  Eigen::AlignedBox2d ground;   // the world's extent (the ground), m
};

// Where everything goes for an image of `size` (deterministic in the run's data).
TrajectoryLayout trajectory_layout(const RunData& run, ImageSize size);

Image draw_trajectory_image(Renderer& renderer, const RunData& run, const RenderOptions& options);

}  // namespace afrlio::tools
