#pragma once
// An offscreen OpenGL context: OSMesa's software rasteriser draws into memory, so rendering works
// on any headless machine (no display, no GPU). OSMesa stays inside gl_context.cpp; drawing code
// includes <GL/gl.h> only in .cpp files.
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace afrlio::tools {

class GlContext {
 public:
  // Creates an RGBA context with a 24-bit depth buffer. Throws std::runtime_error when OSMesa
  // cannot. One GlContext is live per process at a time: the constructor waits for any other to
  // be destroyed, so concurrent runs (montecarlo --jobs) render one after the other.
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes the context current on this thread with a `width` x `height` colour buffer (row 0 at
  // the top), reusing the buffer's memory when the size is unchanged. Throws std::runtime_error
  // when the size is beyond OSMesa's limit.
  void bind(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }

  // glFinish, then the colour buffer: width * height RGBA bytes, top row first.
  const std::vector<std::uint8_t>& read();

 private:
  struct Impl;
  std::unique_lock<std::mutex> lock_;
  std::unique_ptr<Impl> impl_;
  std::vector<std::uint8_t> buffer_;
  int width_ = 0, height_ = 0;
};

}  // namespace afrlio::tools
