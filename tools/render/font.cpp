#include "tools/render/font.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <array>
#include <cstdlib>
#include <map>
#include <string>
#include <tuple>

namespace afrlio::tools {
namespace {

// Common locations, most likely first: Debian/Ubuntu (fonts-dejavu-core), Fedora, Arch, then
// Liberation (metric-compatible with Arial) and macOS.
constexpr std::array kRegularFonts = {
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/local/share/fonts/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/liberation-sans/LiberationSans-Regular.ttf",
    "/System/Library/Fonts/Supplemental/Arial.ttf",
};
constexpr std::array kBoldFonts = {
    "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf",
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans-Bold.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans-Bold.ttf",
    "/usr/share/fonts/TTF/DejaVuSans-Bold.ttf",
    "/usr/local/share/fonts/DejaVuSans-Bold.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Bold.ttf",
    "/usr/share/fonts/liberation-sans/LiberationSans-Bold.ttf",
    "/System/Library/Fonts/Supplemental/Arial Bold.ttf",
};

// Decodes one UTF-8 code point at `i` and advances it; invalid sequences give U+FFFD.
char32_t next_code_point(std::string_view s, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = byte(i);
  int extra = 0;
  char32_t cp = 0;
  if (c < 0x80) {
    ++i;
    return c;
  } else if ((c & 0xE0) == 0xC0) {
    extra = 1, cp = c & 0x1F;
  } else if ((c & 0xF0) == 0xE0) {
    extra = 2, cp = c & 0x0F;
  } else if ((c & 0xF8) == 0xF0) {
    extra = 3, cp = c & 0x07;
  } else {
    ++i;
    return U'\uFFFD';
  }
  if (i + static_cast<std::size_t>(extra) >= s.size()) {
    i = s.size();
    return U'\uFFFD';
  }
  for (int k = 1; k <= extra; ++k) {
    const unsigned char cc = byte(i + static_cast<std::size_t>(k));
    if ((cc & 0xC0) != 0x80) {
      i += static_cast<std::size_t>(k);
      return U'\uFFFD';
    }
    cp = (cp << 6) | (cc & 0x3F);
  }
  i += static_cast<std::size_t>(extra) + 1;
  return cp;
}

struct Glyph {
  int width = 0, rows = 0;
  int left = 0, top = 0;  // bitmap offset from the pen position (top: rows above the baseline)
  int advance = 0;        // pixels (rounded 26.6)
  unsigned index = 0;     // glyph index, for kerning
  std::vector<std::uint8_t> coverage;
};

}  // namespace

std::filesystem::path find_font(FontWeight weight) {
  if (const char* env = std::getenv("AFRLIO_FONT"); env != nullptr && *env != '\0') {
    const std::filesystem::path p(env);
    if (!std::filesystem::is_regular_file(p))
      throw FontError("AFRLIO_FONT names \"" + p.string() + "\", which is not a font file");
    return p;  // one font for both weights
  }
  const auto search = [](const auto& list) -> std::filesystem::path {
    for (const char* candidate : list)
      if (std::filesystem::is_regular_file(candidate)) return candidate;
    return {};
  };
  if (weight == FontWeight::kBold)
    if (auto bold = search(kBoldFonts); !bold.empty()) return bold;
  if (auto regular = search(kRegularFonts); !regular.empty()) return regular;
  std::string tried;
  for (const char* candidate : kRegularFonts) tried += std::string(tried.empty() ? "" : ", ") + candidate;
  throw FontError("no TrueType font found for the rendered images (tried " + tried +
                  "); install fonts-dejavu-core or set AFRLIO_FONT to a .ttf file");
}

struct FontLibrary::Impl {
  FT_Library library = nullptr;
  std::array<FT_Face, 2> faces{nullptr, nullptr};
  std::array<int, 2> face_size{0, 0};
  std::map<std::tuple<int, int, char32_t>, Glyph> cache;  // (weight, size, code point)

  ~Impl() {
    for (FT_Face f : faces)
      if (f != nullptr) FT_Done_Face(f);
    if (library != nullptr) FT_Done_FreeType(library);
  }

  FT_Face face(FontWeight weight, int pixel_size) {
    const int w = weight == FontWeight::kBold ? 1 : 0;
    if (face_size[static_cast<std::size_t>(w)] != pixel_size) {
      if (FT_Set_Pixel_Sizes(faces[static_cast<std::size_t>(w)], 0,
                             static_cast<FT_UInt>(pixel_size)) != 0)
        throw FontError("FreeType cannot scale the font to " + std::to_string(pixel_size) + " px");
      face_size[static_cast<std::size_t>(w)] = pixel_size;
    }
    return faces[static_cast<std::size_t>(w)];
  }

  const Glyph& glyph(FontWeight weight, int pixel_size, char32_t cp) {
    const int w = weight == FontWeight::kBold ? 1 : 0;
    const auto key = std::make_tuple(w, pixel_size, cp);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
    FT_Face f = face(weight, pixel_size);
    Glyph g;
    g.index = FT_Get_Char_Index(f, cp);
    if (g.index == 0) g.index = FT_Get_Char_Index(f, U'?');
    if (FT_Load_Glyph(f, g.index, FT_LOAD_DEFAULT) == 0 &&
        FT_Render_Glyph(f->glyph, FT_RENDER_MODE_NORMAL) == 0) {
      const FT_Bitmap& bm = f->glyph->bitmap;
      g.width = static_cast<int>(bm.width);
      g.rows = static_cast<int>(bm.rows);
      g.left = f->glyph->bitmap_left;
      g.top = f->glyph->bitmap_top;
      g.advance = static_cast<int>((f->glyph->advance.x + 32) >> 6);
      g.coverage.resize(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.rows));
      for (int r = 0; r < g.rows; ++r)
        std::copy_n(bm.buffer + static_cast<std::ptrdiff_t>(r) * bm.pitch, g.width,
                    g.coverage.data() + static_cast<std::size_t>(r) * g.width);
    }
    return cache.emplace(key, std::move(g)).first->second;
  }

  int kerning(FontWeight weight, int pixel_size, unsigned left, unsigned right) {
    FT_Face f = face(weight, pixel_size);
    if (!FT_HAS_KERNING(f) || left == 0 || right == 0) return 0;
    FT_Vector delta{0, 0};
    if (FT_Get_Kerning(f, left, right, FT_KERNING_DEFAULT, &delta) != 0) return 0;
    return static_cast<int>((delta.x + 32) >> 6);
  }

  // Lays out the line: calls place(glyph, pen_x) for every glyph and returns the extent.
  template <typename Place>
  TextExtent layout(std::string_view s, int pixel_size, FontWeight weight, Place&& place) {
    FT_Face f = face(weight, pixel_size);
    TextExtent e;
    e.ascent = static_cast<int>((f->size->metrics.ascender + 63) >> 6);
    e.descent = static_cast<int>((-f->size->metrics.descender + 63) >> 6);
    int pen = 0;
    unsigned previous = 0;
    for (std::size_t i = 0; i < s.size();) {
      const char32_t cp = next_code_point(s, i);
      const Glyph& g = glyph(weight, pixel_size, cp);
      pen += kerning(weight, pixel_size, previous, g.index);
      place(g, pen);
      pen += g.advance;
      previous = g.index;
    }
    e.width = pen;
    return e;
  }
};

FontLibrary::FontLibrary() : impl_(std::make_unique<Impl>()) {
  if (FT_Init_FreeType(&impl_->library) != 0) throw FontError("FreeType cannot be initialised");
  for (const FontWeight w : {FontWeight::kRegular, FontWeight::kBold}) {
    const std::filesystem::path file = find_font(w);
    FT_Face& f = impl_->faces[w == FontWeight::kBold ? 1 : 0];
    if (FT_New_Face(impl_->library, file.c_str(), 0, &f) != 0) {
      f = nullptr;
      throw FontError("FreeType cannot read the font file \"" + file.string() + "\"");
    }
  }
}

FontLibrary::~FontLibrary() = default;

TextExtent FontLibrary::measure(std::string_view utf8, int pixel_size, FontWeight weight) {
  return impl_->layout(utf8, pixel_size, weight, [](const Glyph&, int) {});
}

TextBitmap FontLibrary::render(std::string_view utf8, int pixel_size, FontWeight weight) {
  const TextExtent e = measure(utf8, pixel_size, weight);
  // Glyphs may overhang the advance box (italic-like shapes, the first glyph's negative
  // bearing): pad both sides so nothing is cut.
  const int pad = std::max(2, pixel_size / 4);
  TextBitmap bm;
  bm.width = e.width + 2 * pad;
  bm.ascent = e.ascent;
  bm.origin_x = pad;
  bm.height = e.ascent + e.descent;
  bm.alpha.assign(static_cast<std::size_t>(bm.width) * static_cast<std::size_t>(bm.height), 0);
  impl_->layout(utf8, pixel_size, weight, [&](const Glyph& g, int pen) {
    for (int r = 0; r < g.rows; ++r) {
      const int y = bm.ascent - g.top + r;
      if (y < 0 || y >= bm.height) continue;
      for (int c = 0; c < g.width; ++c) {
        const int x = pad + pen + g.left + c;
        if (x < 0 || x >= bm.width) continue;
        std::uint8_t& dst = bm.alpha[static_cast<std::size_t>(y) * bm.width + x];
        dst = std::max(dst, g.coverage[static_cast<std::size_t>(r) * g.width + c]);
      }
    }
  });
  return bm;
}

}  // namespace afrlio::tools
