#pragma once
// Pixel queries on rendered images for the tests.
#include <cmath>
#include <cstddef>

#include <Eigen/Core>

#include "tools/render/image.hpp"

namespace afrlio::tests {

// True when a pixel of exactly `colour` lies within `radius` pixels of `centre`.
inline bool colour_near(const tools::Image& img, const Eigen::Vector2d& centre, double radius,
                        tools::Rgb colour) {
  const int r = static_cast<int>(std::ceil(radius));
  const int cx = static_cast<int>(std::floor(centre.x())), cy = static_cast<int>(std::floor(centre.y()));
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      if (dx * dx + dy * dy > radius * radius) continue;
      if (img.contains(cx + dx, cy + dy) && img.at(cx + dx, cy + dy) == colour) return true;
    }
  return false;
}

// Pixels of exactly `colour` in the rectangle [x0, x1) x [y0, y1) (clamped to the image).
template <typename Pred>
std::size_t count_where(const tools::Image& img, int x0, int y0, int x1, int y1, Pred pred) {
  std::size_t n = 0;
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x)
      if (pred(x, y, img.at(x, y))) ++n;
  return n;
}

}  // namespace afrlio::tests
