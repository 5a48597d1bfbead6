#pragma once
// Drawing on an offscreen GL context in image pixels (x right, y down, origin at the top-left
// corner, pixel centres at +0.5). The canvas renders at `supersample` times the image size and
// averages blocks when finished (anti-aliasing with exact integer arithmetic), so every primitive
// is deterministic: same calls, same bytes. Opaque colours (alpha 255) are written exactly; a
// pixel whose whole area lies inside a primitive has exactly its colour in the image.
//
// Calls are recorded and replayed by finish() once per tile of the supersampled frame (a grid of
// supersample x supersample tiles, each about the image's size), so the GL buffer stays the size
// of the image whatever the supersampling: touching fresh memory is what costs most in OSMesa.
#include <array>
#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "tools/render/font.hpp"
#include "tools/render/gl_context.hpp"
#include "tools/render/image.hpp"

namespace afrlio::tools {

struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  constexpr Rgba() = default;
  constexpr Rgba(std::uint8_t r_, std::uint8_t g_, std::uint8_t b_, std::uint8_t a_ = 255)
      : r(r_), g(g_), b(b_), a(a_) {}
  constexpr Rgba(Rgb c) : r(c.r), g(c.g), b(c.b), a(255) {}  // NOLINT: an opaque colour
  constexpr Rgba with_alpha(std::uint8_t alpha) const { return {r, g, b, alpha}; }
  constexpr Rgb rgb() const { return {r, g, b}; }
};

enum class HAlign { kLeft, kCenter, kRight };
enum class VAlign { kTop, kMiddle, kBaseline, kBottom };

struct TextStyle {
  double size = 16.0;  // em size in image pixels
  Rgba colour{20, 20, 20};
  FontWeight weight = FontWeight::kRegular;
  HAlign h = HAlign::kLeft;
  VAlign v = VAlign::kBaseline;
  bool vertical = false;  // rotated 90 degrees counter-clockwise (reads bottom to top)
};

// A dash pattern in image pixels; on = 0 means a solid line.
struct Dash {
  double on = 0.0, off = 0.0;
};

class Canvas {
 public:
  // A canvas cleared to `background`. `gl` and `fonts` must outlive it; finish() binds `gl`.
  Canvas(GlContext& gl, FontLibrary& fonts, int width, int height, int supersample, Rgb background);

  int width() const { return width_; }
  int height() const { return height_; }

  // ---- 2D, image pixels ----
  void fill_rect(double x0, double y0, double x1, double y1, Rgba colour);
  void fill_polygon(const std::vector<Eigen::Vector2d>& convex, Rgba colour);
  void fill_triangles(const std::vector<Eigen::Vector2d>& corners, Rgba colour);  // 3 per triangle
  void stroke_rect(double x0, double y0, double x1, double y1, double width, Rgba colour);
  // A polyline `width` pixels wide with round joins and caps (opaque colours only look right:
  // overlapping pieces of a translucent line blend twice).
  void stroke(const std::vector<Eigen::Vector2d>& points, double width, Rgba colour,
              bool closed = false, Dash dash = {});
  void disc(const Eigen::Vector2d& centre, double radius, Rgba colour);
  void ring(const Eigen::Vector2d& centre, double radius, double width, Rgba colour);
  void cross(const Eigen::Vector2d& centre, double half_size, double width, Rgba colour);
  // Only pixels inside [x0, x1) x [y0, y1) are drawn until clear_clip().
  void clip(double x0, double y0, double x1, double y1);
  void clear_clip();

  // Text anchored at (x, y) per style.h / style.v; returns its extent in image pixels.
  TextExtent text(std::string_view utf8, double x, double y, const TextStyle& style);
  TextExtent measure(std::string_view utf8, double size, FontWeight weight = FontWeight::kRegular);

  // ---- 3D: column-major OpenGL matrices; depth-tested; ends with begin_2d() ----
  void begin_3d(const Eigen::Matrix4d& projection, const Eigen::Matrix4d& view);
  void triangles_3d(const std::vector<Eigen::Vector3f>& corners, const std::vector<Rgba>& colours);
  void points_3d(const std::vector<Eigen::Vector3f>& points, const std::vector<Rgba>& colours,
                 double size);
  void lines_3d(const std::vector<Eigen::Vector3f>& ends, const std::vector<Rgba>& colours,
                double width);
  void begin_2d();

  // Renders everything recorded, tile by tile, and returns the anti-aliased image.
  Image finish();

  // One tile of the supersampled frame: framebuffer pixels [x0, x0 + w) x [y0, y0 + h).
  struct Tile {
    int x0 = 0, y0 = 0, w = 0, h = 0;
  };

 private:
  void triangles(std::vector<float> xy, Rgba colour);
  void record(std::function<void(const Tile&)> command) { commands_.push_back(std::move(command)); }

  GlContext& gl_;
  FontLibrary& fonts_;
  int width_, height_, ss_;
  Rgb background_;
  std::vector<std::function<void(const Tile&)>> commands_;
};

}  // namespace afrlio::tools
