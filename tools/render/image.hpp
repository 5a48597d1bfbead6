#pragma once
// An 8-bit RGB raster, top row first: what the renderer produces and what PNG files hold.
#include <cstdint>
#include <vector>

namespace afrlio::tools {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, row-major, top row first

  Image() = default;
  Image(int w, int h);
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  Rgb at(int x, int y) const;  // precondition: contains(x, y)
};

// Averages each `factor` x `factor` block of an RGBA raster (top row first) into one RGB pixel,
// rounding to nearest: supersampling anti-aliasing with exact integer arithmetic, so the result
// depends on the input bytes only. `width` and `height` are the source's and must be multiples of
// `factor`; throws std::invalid_argument otherwise.
Image downsample_rgba(const std::vector<std::uint8_t>& rgba, int width, int height, int factor);

}  // namespace afrlio::tools
