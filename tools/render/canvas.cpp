#include "tools/render/canvas.hpp"

#include "tools/render/tessellate.hpp"

#define GL_GLEXT_PROTOTYPES 1  // glWindowPos2i (OpenGL 1.4), exported by OSMesa
#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace afrlio::tools {

using tessellate::circle_sides;
using tessellate::dashes;
using tessellate::push;
using tessellate::push_disc;
using tessellate::push_quad;
Canvas::Canvas(GlContext& gl, FontLibrary& fonts, int width, int height, int supersample,
               Rgb background)
    : gl_(gl), fonts_(fonts), width_(width), height_(height), ss_(supersample),
      background_(background) {
  if (width <= 0 || height <= 0 || supersample < 1 || supersample > 8)
    throw std::invalid_argument("canvas " + std::to_string(width) + " x " +
                                std::to_string(height) + " with supersampling " +
                                std::to_string(supersample) + " is not a valid image");
}

namespace {

// The image-pixel rectangle a tile shows, as an orthographic projection (y down).
void tile_ortho(const Canvas::Tile& t, int ss) {
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(static_cast<double>(t.x0) / ss, static_cast<double>(t.x0 + t.w) / ss,
          static_cast<double>(t.y0 + t.h) / ss, static_cast<double>(t.y0) / ss, -1.0, 1.0);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
}

void blend_for(std::uint8_t alpha) {
  if (alpha == 255) {
    glDisable(GL_BLEND);
  } else {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  }
}

}  // namespace

void Canvas::begin_2d() {
  record([ss = ss_](const Tile& t) {
    glDisable(GL_DEPTH_TEST);
    tile_ortho(t, ss);
  });
}

void Canvas::triangles(std::vector<float> xy, Rgba colour) {
  if (xy.size() < 6) return;
  record([xy = std::move(xy), colour](const Tile&) {
    blend_for(colour.a);
    glColor4ub(colour.r, colour.g, colour.b, colour.a);
    glEnableClientState(GL_VERTEX_ARRAY);
    glVertexPointer(2, GL_FLOAT, 0, xy.data());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(xy.size() / 2));
    glDisableClientState(GL_VERTEX_ARRAY);
  });
}

void Canvas::fill_rect(double x0, double y0, double x1, double y1, Rgba colour) {
  std::vector<float> xy;
  push_quad(xy, {x0, y0}, {x1, y0}, {x1, y1}, {x0, y1});
  triangles(std::move(xy), colour);
}

void Canvas::fill_polygon(const std::vector<Eigen::Vector2d>& convex, Rgba colour) {
  std::vector<float> xy;
  for (std::size_t k = 2; k < convex.size(); ++k) {
    push(xy, convex[0]);
    push(xy, convex[k - 1]);
    push(xy, convex[k]);
  }
  triangles(std::move(xy), colour);
}

void Canvas::fill_triangles(const std::vector<Eigen::Vector2d>& corners, Rgba colour) {
  std::vector<float> xy;
  for (std::size_t k = 0; k + 2 < corners.size(); k += 3) {
    push(xy, corners[k]);
    push(xy, corners[k + 1]);
    push(xy, corners[k + 2]);
  }
  triangles(std::move(xy), colour);
}

void Canvas::stroke_rect(double x0, double y0, double x1, double y1, double w, Rgba colour) {
  const double h = 0.5 * w;
  std::vector<float> xy;
  push_quad(xy, {x0 - h, y0 - h}, {x1 + h, y0 - h}, {x1 + h, y0 + h}, {x0 - h, y0 + h});
  push_quad(xy, {x0 - h, y1 - h}, {x1 + h, y1 - h}, {x1 + h, y1 + h}, {x0 - h, y1 + h});
  push_quad(xy, {x0 - h, y0 + h}, {x0 + h, y0 + h}, {x0 + h, y1 - h}, {x0 - h, y1 - h});
  push_quad(xy, {x1 - h, y0 + h}, {x1 + h, y0 + h}, {x1 + h, y1 - h}, {x1 - h, y1 - h});
  triangles(std::move(xy), colour);
}

void Canvas::stroke(const std::vector<Eigen::Vector2d>& points, double w, Rgba colour, bool closed,
                    Dash dash) {
  if (points.empty() || !(w > 0.0)) return;
  std::vector<Eigen::Vector2d> pts = points;
  if (closed && pts.size() > 2) pts.push_back(pts.front());
  const double r = 0.5 * w;
  const int sides = circle_sides(r * ss_);
  std::vector<float> xy;
  for (const auto& piece : dashes(pts, dash)) {
    for (std::size_t i = 0; i < piece.size(); ++i) {
      push_disc(xy, piece[i], r, sides);
      if (i == 0) continue;
      const Eigen::Vector2d d = piece[i] - piece[i - 1];
      const double len = d.norm();
      if (!(len > 1e-9)) continue;
      const Eigen::Vector2d n = Eigen::Vector2d(-d.y(), d.x()) * (r / len);
      push_quad(xy, piece[i - 1] + n, piece[i] + n, piece[i] - n, piece[i - 1] - n);
    }
  }
  triangles(std::move(xy), colour);
}

void Canvas::disc(const Eigen::Vector2d& centre, double radius, Rgba colour) {
  std::vector<float> xy;
  push_disc(xy, centre, radius, circle_sides(radius * ss_));
  triangles(std::move(xy), colour);
}

void Canvas::ring(const Eigen::Vector2d& centre, double radius, double w, Rgba colour) {
  const double r0 = std::max(0.0, radius - 0.5 * w), r1 = radius + 0.5 * w;
  const int sides = circle_sides(r1 * ss_);
  std::vector<float> xy;
  for (int k = 0; k < sides; ++k) {
    const double a0 = 2.0 * std::numbers::pi * k / sides;
    const double a1 = 2.0 * std::numbers::pi * (k + 1) / sides;
    const Eigen::Vector2d u0(std::cos(a0), std::sin(a0)), u1(std::cos(a1), std::sin(a1));
    push_quad(xy, centre + r0 * u0, centre + r1 * u0, centre + r1 * u1, centre + r0 * u1);
  }
  triangles(std::move(xy), colour);
}

void Canvas::cross(const Eigen::Vector2d& c, double s, double w, Rgba colour) {
  const double h = 0.5 * w / std::numbers::sqrt2;
  std::vector<float> xy;
  // Two bars with square ends, so the arms end exactly at +-s.
  push_quad(xy, c + Eigen::Vector2d(-s + h, -s - h), c + Eigen::Vector2d(s + h, s - h),
            c + Eigen::Vector2d(s - h, s + h), c + Eigen::Vector2d(-s - h, -s + h));
  push_quad(xy, c + Eigen::Vector2d(-s - h, s - h), c + Eigen::Vector2d(s - h, -s - h),
            c + Eigen::Vector2d(s + h, -s + h), c + Eigen::Vector2d(-s + h, s + h));
  triangles(std::move(xy), colour);
}

void Canvas::clip(double x0, double y0, double x1, double y1) {
  const auto fb = [&](double v) { return static_cast<GLint>(std::lround(v * ss_)); };
  const GLint left = fb(x0), right = fb(x1), top = fb(y0), bottom = fb(y1);
  record([=](const Tile& t) {
    glEnable(GL_SCISSOR_TEST);
    glScissor(left - t.x0, t.y0 + t.h - bottom, std::max(0, right - left), std::max(0, bottom - top));
  });
}

void Canvas::clear_clip() {
  record([](const Tile&) { glDisable(GL_SCISSOR_TEST); });
}

TextExtent Canvas::measure(std::string_view utf8, double size, FontWeight weight) {
  const int px = std::max(1, static_cast<int>(std::lround(size * ss_)));
  TextExtent e = fonts_.measure(utf8, px, weight);
  e.width = (e.width + ss_ / 2) / ss_;
  e.ascent = (e.ascent + ss_ / 2) / ss_;
  e.descent = (e.descent + ss_ / 2) / ss_;
  return e;
}

TextExtent Canvas::text(std::string_view utf8, double x, double y, const TextStyle& style) {
  if (utf8.empty()) return {};
  const int px = std::max(1, static_cast<int>(std::lround(style.size * ss_)));
  const TextBitmap bm = fonts_.render(utf8, px, style.weight);
  const int adv = bm.width - 2 * bm.origin_x;
  // Along the text: where the pen starts; across: where the baseline lies (framebuffer pixels).
  const double along = (style.vertical ? y : x) * ss_;
  const double across = (style.vertical ? x : y) * ss_;
  double pen = along;
  const double sign = style.vertical ? 1.0 : -1.0;  // vertical text runs towards -y
  if (style.h == HAlign::kCenter) pen += sign * 0.5 * adv;
  if (style.h == HAlign::kRight) pen += sign * adv;
  double base = across;
  switch (style.v) {
    case VAlign::kTop: base = across + bm.ascent; break;
    case VAlign::kMiddle: base = across + 0.5 * (bm.ascent - (bm.height - bm.ascent)); break;
    case VAlign::kBaseline: break;
    case VAlign::kBottom: base = across - (bm.height - bm.ascent); break;
  }

  // RGBA rows bottom first, as glDrawPixels reads them.
  int w = bm.width, h = bm.height, left = 0, top = 0;
  std::vector<std::uint8_t> rgba;
  const auto coverage_at = [&](int col, int row) {
    return bm.alpha[static_cast<std::size_t>(row) * bm.width + col];
  };
  const auto put = [&](std::size_t i, std::uint8_t cov) {
    rgba[i] = style.colour.r;
    rgba[i + 1] = style.colour.g;
    rgba[i + 2] = style.colour.b;
    rgba[i + 3] = static_cast<std::uint8_t>((cov * style.colour.a + 127) / 255);
  };
  if (!style.vertical) {
    left = static_cast<int>(std::lround(pen)) - bm.origin_x;
    top = static_cast<int>(std::lround(base)) - bm.ascent;
    rgba.resize(static_cast<std::size_t>(w) * h * 4);
    for (int row = 0; row < h; ++row)
      for (int col = 0; col < w; ++col)
        put((static_cast<std::size_t>(h - 1 - row) * w + col) * 4, coverage_at(col, row));
  } else {
    // Rotated 90 degrees counter-clockwise: column c of the text becomes row (width - 1 - c).
    w = bm.height;
    h = bm.width;
    left = static_cast<int>(std::lround(base)) - bm.ascent;
    top = static_cast<int>(std::lround(pen)) - (bm.width - bm.origin_x);
    rgba.resize(static_cast<std::size_t>(w) * h * 4);
    for (int row = 0; row < h; ++row)      // rotated row, top first
      for (int col = 0; col < w; ++col) {  // rotated column
        const int src_col = bm.width - 1 - row, src_row = col;
        put((static_cast<std::size_t>(h - 1 - row) * w + col) * 4, coverage_at(src_col, src_row));
      }
  }
  record([rgba = std::move(rgba), left, top, w, h](const Tile& t) {
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glWindowPos2i(left - t.x0, t.y0 + t.h - (top + h));
    glDrawPixels(w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  });
  TextExtent e;
  e.width = (adv + ss_ / 2) / ss_;
  e.ascent = (bm.ascent + ss_ / 2) / ss_;
  e.descent = (bm.height - bm.ascent + ss_ / 2) / ss_;
  return e;
}

void Canvas::begin_3d(const Eigen::Matrix4d& projection, const Eigen::Matrix4d& view) {
  record([projection, view, W = width_ * ss_, H = height_ * ss_](const Tile& t) {
    // The tile's part of the full frame's clip space, stretched over the tile's viewport.
    const double sx = static_cast<double>(W) / t.w, sy = static_cast<double>(H) / t.h;
    const double cx = (2.0 * t.x0 + t.w) / W - 1.0;        // tile centre, NDC x
    const double cy = 1.0 - (2.0 * t.y0 + t.h) / H;        // tile centre, NDC y (up)
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T(0, 0) = sx;
    T(0, 3) = -sx * cx;
    T(1, 1) = sy;
    T(1, 3) = -sy * cy;
    const Eigen::Matrix4d P = T * projection;
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(P.data());
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixd(view.data());
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glClear(GL_DEPTH_BUFFER_BIT);
  });
}

namespace {

void check_3d(const std::vector<Eigen::Vector3f>& pts, const std::vector<Rgba>& colours) {
  if (colours.size() != pts.size())
    throw std::invalid_argument("3D primitives need one colour per vertex (" +
                                std::to_string(pts.size()) + " vertices, " +
                                std::to_string(colours.size()) + " colours)");
}

void draw_3d(GLenum mode, const std::vector<Eigen::Vector3f>& pts, const std::vector<Rgba>& colours) {
  const bool translucent =
      std::any_of(colours.begin(), colours.end(), [](const Rgba& c) { return c.a != 255; });
  if (translucent) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  } else {
    glDisable(GL_BLEND);
  }
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float) && sizeof(Rgba) == 4);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, pts.data());
  glColorPointer(4, GL_UNSIGNED_BYTE, 0, colours.data());
  glDrawArrays(mode, 0, static_cast<GLsizei>(pts.size()));
  glDisableClientState(GL_COLOR_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
}

}  // namespace

void Canvas::triangles_3d(const std::vector<Eigen::Vector3f>& corners,
                          const std::vector<Rgba>& colours) {
  if (corners.empty()) return;
  check_3d(corners, colours);
  record([corners, colours](const Tile&) { draw_3d(GL_TRIANGLES, corners, colours); });
}

void Canvas::points_3d(const std::vector<Eigen::Vector3f>& points, const std::vector<Rgba>& colours,
                       double size) {
  if (points.empty()) return;
  check_3d(points, colours);
  record([points, colours, px = static_cast<GLfloat>(std::max(1.0, size * ss_))](const Tile&) {
    glPointSize(px);
    draw_3d(GL_POINTS, points, colours);
  });
}

void Canvas::lines_3d(const std::vector<Eigen::Vector3f>& ends, const std::vector<Rgba>& colours,
                      double width) {
  if (ends.empty()) return;
  check_3d(ends, colours);
  record([ends, colours, px = static_cast<GLfloat>(std::max(1.0, width * ss_))](const Tile&) {
    glLineWidth(px);
    draw_3d(GL_LINES, ends, colours);
  });
}

Image Canvas::finish() {
  // ss x ss tiles, each tile_w x tile_h image pixels (the last row and column may overhang).
  const int tile_w = (width_ + ss_ - 1) / ss_, tile_h = (height_ + ss_ - 1) / ss_;
  const int fb_w = tile_w * ss_, fb_h = tile_h * ss_;
  gl_.bind(fb_w, fb_h);
  glViewport(0, 0, fb_w, fb_h);
  glDisable(GL_DITHER);
  glDisable(GL_LIGHTING);
  glDisable(GL_CULL_FACE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glDisableClientState(GL_COLOR_ARRAY);
  Image out(width_, height_);
  for (int ty = 0; ty < ss_; ++ty) {
    for (int tx = 0; tx < ss_; ++tx) {
      const Tile tile{tx * fb_w, ty * fb_h, fb_w, fb_h};
      glDisable(GL_SCISSOR_TEST);
      glClearColor(background_.r / 255.0f, background_.g / 255.0f, background_.b / 255.0f, 1.0f);
      glClearDepth(1.0);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      glDisable(GL_DEPTH_TEST);
      tile_ortho(tile, ss_);
      for (const auto& command : commands_) command(tile);
      const Image block = downsample_rgba(gl_.read(), fb_w, fb_h, ss_);
      // Copy the block into its place, cropped to the image.
      const int ox = tx * tile_w, oy = ty * tile_h;
      const int cw = std::min(tile_w, width_ - ox);
      for (int y = 0; y < tile_h && oy + y < height_; ++y)
        std::copy_n(block.rgb.data() + static_cast<std::size_t>(y) * tile_w * 3, cw * 3,
                    out.rgb.data() + (static_cast<std::size_t>(oy + y) * width_ + ox) * 3);
    }
  }
  glDisable(GL_SCISSOR_TEST);
  return out;
}

}  // namespace afrlio::tools
