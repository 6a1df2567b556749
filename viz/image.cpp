#include "image.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace shearer::viz {

void Image::resize(int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("image: size must be positive");
  w_ = width;
  h_ = height;
  px_.assign(static_cast<std::size_t>(w_) * h_ * 3, 0);
}

void Image::blend(int x, int y, const Rgba& c, float cover) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
  const float a = std::clamp(c.a * cover, 0.0f, 1.0f);
  std::uint8_t* p = &px_[(static_cast<std::size_t>(y) * w_ + x) * 3];
  const float src[3] = {c.b, c.g, c.r};
  for (int k = 0; k < 3; ++k)
    p[k] = static_cast<std::uint8_t>(std::lround(p[k] * (1 - a) + 255.0f * src[k] * a));
}

void Image::fillRect(int x0, int y0, int x1, int y1, const Rgba& c) {
  x0 = std::max(0, x0);
  y0 = std::max(0, y0);
  x1 = std::min(w_, x1);
  y1 = std::min(h_, y1);
  if (x1 <= x0 || y1 <= y0) return;
  if (c.a >= 1.0f) {
    // Opaque: write the first row, then copy it.
    const std::uint8_t px[3] = {static_cast<std::uint8_t>(std::lround(255 * c.b)),
                                static_cast<std::uint8_t>(std::lround(255 * c.g)),
                                static_cast<std::uint8_t>(std::lround(255 * c.r))};
    std::uint8_t* first = row(y0) + 3 * x0;
    for (int x = 0; x < x1 - x0; ++x) std::memcpy(first + 3 * x, px, 3);
    for (int y = y0 + 1; y < y1; ++y) std::memcpy(row(y) + 3 * x0, first, 3 * (x1 - x0));
    return;
  }
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) blend(x, y, c);
}

void Image::polyline(const std::vector<float>& xs, const std::vector<float>& ys, float width,
                     const Rgba& c) {
  const std::size_t n = std::min(xs.size(), ys.size());
  if (n < 2) return;
  const float hw = 0.5f * width;
  // Coverage from the distance to the nearest segment: each pixel near the line takes the
  // largest coverage of the segments around it, so joints are not drawn twice.
  int bx0 = w_, by0 = h_, bx1 = -1, by1 = -1;
  for (std::size_t i = 0; i < n; ++i) {
    bx0 = std::min(bx0, static_cast<int>(std::floor(xs[i] - hw - 1)));
    bx1 = std::max(bx1, static_cast<int>(std::ceil(xs[i] + hw + 1)));
    by0 = std::min(by0, static_cast<int>(std::floor(ys[i] - hw - 1)));
    by1 = std::max(by1, static_cast<int>(std::ceil(ys[i] + hw + 1)));
  }
  bx0 = std::max(bx0, 0);
  by0 = std::max(by0, 0);
  bx1 = std::min(bx1, w_ - 1);
  by1 = std::min(by1, h_ - 1);
  if (bx1 < bx0 || by1 < by0) return;
  const int bw = bx1 - bx0 + 1, bh = by1 - by0 + 1;
  std::vector<float> cover(static_cast<std::size_t>(bw) * bh, 0.0f);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const float ax = xs[i], ay = ys[i], dx = xs[i + 1] - ax, dy = ys[i + 1] - ay;
    const float len2 = dx * dx + dy * dy;
    const int x0 = std::max(bx0, static_cast<int>(std::floor(std::min(ax, xs[i + 1]) - hw - 1)));
    const int x1 = std::min(bx1, static_cast<int>(std::ceil(std::max(ax, xs[i + 1]) + hw + 1)));
    const int y0 = std::max(by0, static_cast<int>(std::floor(std::min(ay, ys[i + 1]) - hw - 1)));
    const int y1 = std::min(by1, static_cast<int>(std::ceil(std::max(ay, ys[i + 1]) + hw + 1)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const float px = x + 0.5f - ax, py = y + 0.5f - ay;
        const float t = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0f, 1.0f) : 0.0f;
        const float d = std::hypot(px - t * dx, py - t * dy);
        const float cv = std::clamp(hw + 0.5f - d, 0.0f, 1.0f);
        float& dst = cover[static_cast<std::size_t>(y - by0) * bw + (x - bx0)];
        dst = std::max(dst, cv);
      }
  }
  for (int y = 0; y < bh; ++y)
    for (int x = 0; x < bw; ++x) {
      const float cv = cover[static_cast<std::size_t>(y) * bw + x];
      if (cv > 0) blend(x + bx0, y + by0, c, cv);
    }
}

void Image::dashedHLine(float x0, float x1, float y, float width, float dash, const Rgba& c) {
  for (float x = x0; x < x1; x += 2 * dash) polyline({x, std::min(x + dash, x1)}, {y, y}, width, c);
}

void Image::writePng(const std::string& path) const {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) throw std::runtime_error("cannot write " + path);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng: cannot start writing " + path);
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng: error writing " + path);
  }
  png_init_io(png, f.get());
  png_set_IHDR(png, info, w_, h_, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_set_bgr(png);  // the rows are stored blue first
  for (int y = 0; y < h_; ++y)
    png_write_row(png, const_cast<png_bytep>(px_.data() + static_cast<std::size_t>(y) * w_ * 3));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

}  // namespace shearer::viz
