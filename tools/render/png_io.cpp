#include "tools/render/png_io.hpp"

#include <png.h>

#include <csetjmp>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "tools/io/atomic_write.hpp"

namespace afrlio::tools {
namespace {

// zlib level 6 (zlib's default) with the "Up" filter only: on these flat-coloured plots it is
// within 3 % of libpng's adaptive filtering in size at half its time (measured on trajectory.png:
// 96 kB in 26 ms against 93 kB in 56 ms).
constexpr int kCompressionLevel = 6;

void append_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}

void flush_nothing(png_structp) {}

// libpng reports errors by longjmp to the setjmp in write_rows (its documented protocol); the
// message is kept for the exception thrown once back in C++ frames.
struct ErrorSink {
  char message[256] = {};
};

void on_error(png_structp png, png_const_charp message) {
  auto* sink = static_cast<ErrorSink*>(png_get_error_ptr(png));
  std::strncpy(sink->message, message, sizeof sink->message - 1);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

// Only trivially destructible locals here: a longjmp back to this frame skips no destructor.
bool write_rows(png_structp png, png_infop info, const Image& image, std::string* out) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, out, append_bytes, flush_nothing);
  png_set_compression_level(png, kCompressionLevel);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::size_t stride = static_cast<std::size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, image.rgb.data() + static_cast<std::size_t>(y) * stride);
  png_write_end(png, nullptr);
  return true;
}

}  // namespace

std::string encode_png(const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    throw std::runtime_error("cannot encode an empty or inconsistent image as PNG");
  ErrorSink sink;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_error, on_warning);
  if (png == nullptr) throw std::runtime_error("libpng: cannot create a write struct");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("libpng: cannot create an info struct");
  }
  std::string out;
  out.reserve(image.rgb.size() / 8);
  const bool ok = write_rows(png, info, image, &out);
  png_destroy_write_struct(&png, &info);
  if (!ok) throw std::runtime_error(std::string("libpng: ") + sink.message);
  return out;
}

void write_png(const std::filesystem::path& file, const Image& image) {
  std::string bytes;
  try {
    bytes = encode_png(image);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
  write_file_atomically(file, bytes);
}

Image read_png(const std::filesystem::path& file) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&img, file.c_str()) == 0)
    throw std::invalid_argument(file.string() + ": not a readable PNG file (" + img.message + ")");
  img.format = PNG_FORMAT_RGB;
  if (img.width == 0 || img.height == 0 || img.width > 65536 || img.height > 65536) {
    png_image_free(&img);
    throw std::invalid_argument(file.string() + ": PNG size out of range");
  }
  Image out(static_cast<int>(img.width), static_cast<int>(img.height));
  const png_color black{0, 0, 0};
  if (png_image_finish_read(&img, &black, out.rgb.data(), 0, nullptr) == 0) {
    const std::string message = img.message;
    png_image_free(&img);
    throw std::invalid_argument(file.string() + ": cannot decode the PNG file (" + message + ")");
  }
  return out;
}

}  // namespace afrlio::tools
