#pragma once
// The top-down map transform of trajectory.png: world metres (x east, y north) to image pixels
// (x right, y down), one scale for both axes.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tools/render/plot.hpp"

namespace afrlio::tools {

struct MapView {
  Eigen::AlignedBox2d world;  // the visible world rectangle, m
  Rect panel;                 // where it is drawn, image pixels
  double px_per_m = 1.0;

  Eigen::Vector2d to_pixel(const Eigen::Vector2d& p_world) const {
    return {panel.x0 + (p_world.x() - world.min().x()) * px_per_m,
            panel.y1 - (p_world.y() - world.min().y()) * px_per_m};
  }
  Eigen::Vector2d to_world(const Eigen::Vector2d& pixel) const {
    return {world.min().x() + (pixel.x() - panel.x0) / px_per_m,
            world.min().y() + (panel.y1 - pixel.y()) / px_per_m};
  }
};

// The view that shows `content` (plus a margin) in `panel`: content centred, the rectangle grown
// along one axis to the panel's aspect ratio, at least `min_extent_m` across.
MapView fit_map_view(const Eigen::AlignedBox2d& content, const Rect& panel, double min_extent_m = 20.0);
// The world size fit_map_view frames for `content` before growing it to the panel's aspect ratio:
// its sizes plus the margin, each at least `min_extent_m`.
Eigen::Vector2d framed_size(const Eigen::AlignedBox2d& content, double min_extent_m = 20.0);

// Every point of `p_world` in image pixels.
std::vector<Eigen::Vector2d> to_pixels(const MapView& view, const std::vector<Eigen::Vector2d>& p_world);

// Cuts a polyline to the pieces inside `box` (Liang-Barsky on every segment).
std::vector<std::vector<Eigen::Vector2d>> clip_polyline(const std::vector<Eigen::Vector2d>& points,
                                                        const Eigen::AlignedBox2d& box);

}  // namespace afrlio::tools
