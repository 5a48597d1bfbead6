#pragma once
// PNG files through libpng: 8-bit RGB, no time stamp or other varying chunk, a fixed compression
// level, so the same image always gives the same bytes.
#include <filesystem>
#include <string>

#include "tools/render/image.hpp"

namespace afrlio::tools {

// The PNG file bytes of `image`. Throws std::runtime_error when libpng fails.
std::string encode_png(const Image& image);

// Writes encode_png(image) to `file` atomically. Throws std::runtime_error naming the file.
void write_png(const std::filesystem::path& file, const Image& image);

// Reads any PNG libpng understands, converted to 8-bit RGB (alpha composited on black, as the
// renderer never writes alpha). Throws std::invalid_argument naming the file.
Image read_png(const std::filesystem::path& file);

}  // namespace afrlio::tools
