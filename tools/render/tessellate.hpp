#pragma once
// 2D shapes as triangle lists (x, y pairs, 3 vertices per triangle), in any pixel unit: what the
// canvas hands to OpenGL.
#include <vector>

#include <Eigen/Core>

#include "tools/render/canvas.hpp"

namespace afrlio::tools::tessellate {

// Sides of the polygon that stands for a circle of `radius_fb` framebuffer pixels: the chord
// error r (1 - cos(pi / n)) stays below about 0.1 px.
int circle_sides(double radius_fb);

void push(std::vector<float>& xy, const Eigen::Vector2d& p);
void push_disc(std::vector<float>& xy, const Eigen::Vector2d& c, double r, int sides);
void push_quad(std::vector<float>& xy, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
               const Eigen::Vector2d& c, const Eigen::Vector2d& d);

// Splits a polyline into its dashes (a solid line, dash.on = 0, is one piece).
std::vector<std::vector<Eigen::Vector2d>> dashes(const std::vector<Eigen::Vector2d>& pts, Dash dash);

}  // namespace afrlio::tools::tessellate
