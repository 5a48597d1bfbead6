#pragma once
// What to draw and how large. Defaults: three 1800 x 1350 images (trajectory.png must be at
// least 1600 x 1200, outputs.md), each rendered at 2 x 2 supersampling.
#include <stdexcept>
#include <string>

#include "tools/render/font.hpp"
#include "tools/render/gl_context.hpp"

namespace afrlio::tools {

struct ImageSize {
  int width = 1800;
  int height = 1350;
};

// Throws std::invalid_argument ("<what> of W x H px is too small (at least ...)") below the minimum.
inline void require_size(const ImageSize& size, int min_width, int min_height, const std::string& what) {
  if (size.width >= min_width && size.height >= min_height) return;
  throw std::invalid_argument(what + " of " + std::to_string(size.width) + " x " + std::to_string(size.height) +
                              " px is too small (at least " + std::to_string(min_width) + " x " +
                              std::to_string(min_height) + ")");
}

struct RenderOptions {
  ImageSize trajectory{1800, 1350};
  ImageSize scene{1800, 1350};
  ImageSize timeline{1800, 1350};
  int supersample = 2;          // 1 (no anti-aliasing) to 4
  bool draw_trajectory = true;  // trajectory.png
  bool draw_scene = true;       // scene.png
  bool draw_timeline = true;    // timeline.png
};

// The GL context and the fonts, created once and shared by every image of a render.
struct Renderer {
  GlContext gl;
  FontLibrary fonts;
};

}  // namespace afrlio::tools
