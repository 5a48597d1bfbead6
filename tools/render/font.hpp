#pragma once
// Text rasterised by FreeType (anti-aliased 8-bit coverage) from a TrueType font found at run
// time: $AFRLIO_FONT when set, else the first of a list of common locations (Debian's
// fonts-dejavu-core first). FreeType stays inside font.cpp.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace afrlio::tools {

enum class FontWeight { kRegular, kBold };

// No usable font: the message lists every location tried and how to fix it.
class FontError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The regular (or bold) font file. Bold falls back to the regular font when no bold face is
// installed. Throws FontError when nothing is found, or when $AFRLIO_FONT names a missing file.
std::filesystem::path find_font(FontWeight weight);

// A line of text: coverage 0..255, top row first; the baseline is `ascent` rows from the top and
// the pen starts `origin_x` columns from the left (padding for glyphs that overhang).
struct TextBitmap {
  int width = 0;
  int height = 0;
  int ascent = 0;
  int origin_x = 0;
  std::vector<std::uint8_t> alpha;
};

struct TextExtent {
  int width = 0;    // advance of the whole line, pixels
  int ascent = 0;   // font ascender above the baseline, pixels
  int descent = 0;  // font descender below the baseline, pixels (positive)
};

// Loads both faces once; glyphs are cached per pixel size. Not thread-safe (one per renderer).
class FontLibrary {
 public:
  FontLibrary();
  ~FontLibrary();
  FontLibrary(const FontLibrary&) = delete;
  FontLibrary& operator=(const FontLibrary&) = delete;

  // `utf8` is decoded as UTF-8 (an invalid byte renders as U+FFFD); `pixel_size` is the em size.
  TextExtent measure(std::string_view utf8, int pixel_size, FontWeight weight);
  TextBitmap render(std::string_view utf8, int pixel_size, FontWeight weight);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace afrlio::tools
