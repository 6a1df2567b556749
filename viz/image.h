// An 8-bit colour image, top row first, with the few 2D drawing operations the overlay needs
// (translucent rectangles, anti-aliased polylines) and PNG output through libpng. The pixels
// are stored blue, green, red (ffmpeg's bgr24): the renderer's BGRA frame becomes an Image by
// dropping alpha, and ffmpeg converts that order to YUV by its unscaled fast path (viz/README.md,
// "Cost").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace shearer::viz {

/// A colour, each channel in [0, 1], with opacity a in [0, 1].
struct Rgba {
  float r = 0, g = 0, b = 0, a = 1;
};

class Image {
 public:
  Image() = default;
  Image(int width, int height) { resize(width, height); }
  void resize(int width, int height);
  int width() const { return w_; }
  int height() const { return h_; }
  /// Pixel (x, y), x to the right, y down from the top row; channel c (0 r, 1 g, 2 b).
  std::uint8_t at(int x, int y, int c) const {
    return px_[(static_cast<std::size_t>(y) * w_ + x) * 3 + (2 - c)];
  }
  /// Row y, 3 bytes a pixel in the order blue, green, red.
  std::uint8_t* row(int y) { return px_.data() + static_cast<std::size_t>(y) * w_ * 3; }
  /// All rows, top first, 3 bytes a pixel in the order blue, green, red (bgr24).
  const std::uint8_t* data() const { return px_.data(); }
  std::uint8_t* data() { return px_.data(); }
  std::size_t bytes() const { return px_.size(); }

  /// Blends colour c into pixel (x, y) with coverage `cover` in [0, 1]; outside: no-op.
  void blend(int x, int y, const Rgba& c, float cover = 1.0f);
  /// Fills the rectangle [x0, x1) x [y0, y1) with c (blended by c.a).
  void fillRect(int x0, int y0, int x1, int y1, const Rgba& c);
  /// Draws an anti-aliased polyline of `width` pixels through (xs[i], ys[i]) (pixels).
  void polyline(const std::vector<float>& xs, const std::vector<float>& ys, float width,
                const Rgba& c);
  /// A dashed horizontal line from x0 to x1 at y, `dash` pixels on and off.
  void dashedHLine(float x0, float x1, float y, float width, float dash, const Rgba& c);

  /// Writes a PNG file (throws std::runtime_error on failure).
  void writePng(const std::string& path) const;

 private:
  int w_ = 0, h_ = 0;
  std::vector<std::uint8_t> px_;
};

}  // namespace shearer::viz
