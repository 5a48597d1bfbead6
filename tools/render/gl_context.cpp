#include "tools/render/gl_context.hpp"

#include <GL/osmesa.h>

#include <stdexcept>
#include <string>

namespace afrlio::tools {
namespace {

std::mutex& context_mutex() {
  static std::mutex m;  // OSMesa contexts are not shared; one renderer at a time per process
  return m;
}

}  // namespace

struct GlContext::Impl {
  OSMesaContext context = nullptr;
  ~Impl() {
    if (context != nullptr) OSMesaDestroyContext(context);
  }
};

GlContext::GlContext() : lock_(context_mutex()), impl_(std::make_unique<Impl>()) {
  impl_->context = OSMesaCreateContextExt(OSMESA_RGBA, /*depthBits=*/24, /*stencilBits=*/0,
                                          /*accumBits=*/0, /*sharelist=*/nullptr);
  if (impl_->context == nullptr)
    throw std::runtime_error("OSMesa cannot create an offscreen OpenGL context");
}

GlContext::~GlContext() {
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  impl_.reset();
}

void GlContext::bind(int width, int height) {
  GLint max_width = 0, max_height = 0;
  OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_width);
  OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_height);
  if (width <= 0 || height <= 0 || (max_width > 0 && width > max_width) ||
      (max_height > 0 && height > max_height))
    throw std::runtime_error("an offscreen image of " + std::to_string(width) + " x " +
                             std::to_string(height) + " px is beyond OSMesa's limit of " +
                             std::to_string(max_width) + " x " + std::to_string(max_height));
  buffer_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  if (OSMesaMakeCurrent(impl_->context, buffer_.data(), GL_UNSIGNED_BYTE, width, height) == 0)
    throw std::runtime_error("OSMesa cannot bind a " + std::to_string(width) + " x " +
                             std::to_string(height) + " buffer");
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // memory row 0 is the top of the image
  width_ = width;
  height_ = height;
}

const std::vector<std::uint8_t>& GlContext::read() {
  glFinish();
  return buffer_;
}

}  // namespace afrlio::tools
