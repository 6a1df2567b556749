#include "text.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <cstdlib>
#include <stdexcept>

namespace shearer::viz {
namespace {

/// Decodes one UTF-8 code point at s[i], advancing i; invalid bytes give U+FFFD.
char32_t nextCodePoint(const std::string& s, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = byte(i);
  int extra = 0;
  char32_t cp = 0;
  if (c < 0x80) {
    ++i;
    return c;
  } else if ((c >> 5) == 0x6) {
    extra = 1;
    cp = c & 0x1f;
  } else if ((c >> 4) == 0xe) {
    extra = 2;
    cp = c & 0x0f;
  } else if ((c >> 3) == 0x1e) {
    extra = 3;
    cp = c & 0x07;
  } else {
    ++i;
    return 0xfffd;
  }
  if (i + extra >= s.size()) {
    i = s.size();
    return 0xfffd;
  }
  for (int k = 1; k <= extra; ++k) {
    if ((byte(i + k) >> 6) != 0x2) {
      i += k;
      return 0xfffd;
    }
    cp = (cp << 6) | (byte(i + k) & 0x3f);
  }
  i += extra + 1;
  return cp;
}

}  // namespace

std::string fontPath(const std::string& style) {
  const char* env = std::getenv("SHEARER_VIZ_FONT_DIR");
  const std::string dir = env && *env ? env : SHEARER_VIZ_FONT_DIR;
  if (style == "sans") return dir + "/DejaVuSans.ttf";
  if (style == "sans-bold") return dir + "/DejaVuSans-Bold.ttf";
  if (style == "mono") return dir + "/DejaVuSansMono.ttf";
  throw std::invalid_argument("unknown font style '" + style + "' (sans, sans-bold, mono)");
}

struct TextRenderer::Impl {
  FT_Library lib = nullptr;
  FT_Face face = nullptr;
};

TextRenderer::TextRenderer(const std::string& font_file, int pixel_size)
    : impl_(std::make_unique<Impl>()), size_(pixel_size) {
  if (pixel_size < 4) throw std::invalid_argument("text: pixel size must be >= 4");
  if (FT_Init_FreeType(&impl_->lib)) throw std::runtime_error("FreeType: cannot initialise");
  if (FT_New_Face(impl_->lib, font_file.c_str(), 0, &impl_->face)) {
    FT_Done_FreeType(impl_->lib);
    throw std::runtime_error("FreeType: cannot load font " + font_file +
                             " (install fonts-dejavu-core or set SHEARER_VIZ_FONT_DIR)");
  }
  FT_Set_Pixel_Sizes(impl_->face, 0, static_cast<FT_UInt>(pixel_size));
  ascent_ = glyph(U'H').top;
}

TextRenderer::~TextRenderer() {
  FT_Done_Face(impl_->face);
  FT_Done_FreeType(impl_->lib);
}

const TextRenderer::Glyph& TextRenderer::glyph(char32_t c) {
  const auto it = cache_.find(c);
  if (it != cache_.end()) return it->second;
  Glyph g;
  if (FT_Load_Char(impl_->face, c, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) == 0) {
    const FT_GlyphSlot s = impl_->face->glyph;
    g.w = static_cast<int>(s->bitmap.width);
    g.h = static_cast<int>(s->bitmap.rows);
    g.left = s->bitmap_left;
    g.top = s->bitmap_top;
    g.advance = static_cast<int>(s->advance.x >> 6);
    g.alpha.resize(static_cast<std::size_t>(g.w) * g.h);
    for (int y = 0; y < g.h; ++y)
      for (int x = 0; x < g.w; ++x)
        g.alpha[static_cast<std::size_t>(y) * g.w + x] = s->bitmap.buffer[y * s->bitmap.pitch + x];
  }
  return cache_.emplace(c, std::move(g)).first->second;
}

int TextRenderer::draw(Image& img, int x, int y, const std::string& text, const Rgba& color) {
  for (std::size_t i = 0; i < text.size();) {
    const Glyph& g = glyph(nextCodePoint(text, i));
    for (int gy = 0; gy < g.h; ++gy)
      for (int gx = 0; gx < g.w; ++gx) {
        const unsigned char a = g.alpha[static_cast<std::size_t>(gy) * g.w + gx];
        if (a) img.blend(x + g.left + gx, y - g.top + gy, color, a / 255.0f);
      }
    x += g.advance;
  }
  return x;
}

int TextRenderer::width(const std::string& text) {
  int w = 0;
  for (std::size_t i = 0; i < text.size();) w += glyph(nextCodePoint(text, i)).advance;
  return w;
}

}  // namespace shearer::viz
