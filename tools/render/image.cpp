#include "tools/render/image.hpp"

#include <cstddef>
#include <stdexcept>
#include <string>

namespace afrlio::tools {

Image::Image(int w, int h) : width(w), height(h) {
  if (w <= 0 || h <= 0)
    throw std::invalid_argument("image size " + std::to_string(w) + " x " + std::to_string(h) +
                                " must be positive");
  rgb.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, 0);
}

Rgb Image::at(int x, int y) const {
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                         static_cast<std::size_t>(x)) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

Image downsample_rgba(const std::vector<std::uint8_t>& rgba, int width, int height, int factor) {
  if (factor < 1 || width % factor != 0 || height % factor != 0 ||
      rgba.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4)
    throw std::invalid_argument("cannot downsample a " + std::to_string(width) + " x " +
                                std::to_string(height) + " raster by " + std::to_string(factor));
  Image out(width / factor, height / factor);
  const unsigned n = static_cast<unsigned>(factor * factor);
  const std::size_t src_stride = static_cast<std::size_t>(width) * 4;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      unsigned sum[3] = {0, 0, 0};
      for (int dy = 0; dy < factor; ++dy) {
        const std::uint8_t* row = rgba.data() +
                                  static_cast<std::size_t>(y * factor + dy) * src_stride +
                                  static_cast<std::size_t>(x * factor) * 4;
        for (int dx = 0; dx < factor; ++dx)
          for (int c = 0; c < 3; ++c) sum[c] += row[dx * 4 + c];
      }
      std::uint8_t* dst = out.rgb.data() + (static_cast<std::size_t>(y) * out.width + x) * 3;
      for (int c = 0; c < 3; ++c) dst[c] = static_cast<std::uint8_t>((sum[c] + n / 2) / n);
    }
  }
  return out;
}

}  // namespace afrlio::tools
