// Text drawn into an Image with FreeType from a Debian font (fonts-dejavu-core).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "image.h"

namespace shearer::viz {

/// Path of a DejaVu font file: "sans", "sans-bold" or "mono". The directory is found at
/// configure time; the environment variable SHEARER_VIZ_FONT_DIR overrides it.
std::string fontPath(const std::string& style);

/// One face at one pixel size, with its rendered glyphs cached.
class TextRenderer {
 public:
  /// Loads the font file; `pixel_size` is the em height in pixels. Throws std::runtime_error.
  TextRenderer(const std::string& font_file, int pixel_size);
  ~TextRenderer();
  TextRenderer(const TextRenderer&) = delete;
  TextRenderer& operator=(const TextRenderer&) = delete;

  /// Draws UTF-8 `text` with its baseline at y and its left edge at x (pixels); returns the
  /// pen position after it.
  int draw(Image& img, int x, int y, const std::string& text, const Rgba& color);
  /// Advance width of UTF-8 `text`, pixels.
  int width(const std::string& text);
  /// Distance from the baseline to the top of a capital, pixels.
  int ascent() const { return ascent_; }
  int pixelSize() const { return size_; }

 private:
  struct Glyph {
    int w = 0, h = 0, left = 0, top = 0, advance = 0;
    std::vector<unsigned char> alpha;
  };
  const Glyph& glyph(char32_t c);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::map<char32_t, Glyph> cache_;
  int size_ = 0;
  int ascent_ = 0;
};

}  // namespace shearer::viz
