#include "camera.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "forces/constants.h"

namespace shearer::viz {

using SimTK::Vec3;

Camera Camera::frame(View view, const std::vector<SweptBound>& bounds, const Viewport& vp,
                     int image_w, int image_h, double margin,
                     const std::vector<SweptBound>& also_visible) {
  if (bounds.empty()) throw std::invalid_argument("camera: nothing to frame");
  if (vp.w <= 0 || vp.h <= 0 || image_w <= 0 || image_h <= 0)
    throw std::invalid_argument("camera: empty viewport");
  Camera c;
  c.w_ = image_w;
  c.h_ = image_h;
  if (view == View::Axial) {
    c.back_ = Vec3(0, 0, 1);
    c.right_ = Vec3(1, 0, 0);
  } else {
    c.back_ = Vec3(0.62, 0.48, 1.0).normalize();
    c.right_ = SimTK::cross(Vec3(0, 1, 0), c.back_).normalize();
  }
  c.up_ = SimTK::cross(c.back_, c.right_);
  // Extents of the bounding cylinders' rims along the camera axes.
  constexpr int kRim = 72;
  double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
  double zlo = 1e30, zhi = -1e30;
  auto extend = [&](const std::vector<SweptBound>& list, bool framed) {
    for (const SweptBound& b : list)
      for (int i = 0; i < kRim; ++i) {
        const double a = kTwoPi * i / kRim;
        for (double z : {b.z0, b.z1}) {
          const Vec3 p = b.axis + Vec3(b.radius * std::cos(a), b.radius * std::sin(a), z);
          const double v[3] = {SimTK::dot(p, c.right_), SimTK::dot(p, c.up_),
                               SimTK::dot(p, c.back_)};
          for (int k = 0; framed && k < 3; ++k) {
            lo[k] = std::min(lo[k], v[k]);
            hi[k] = std::max(hi[k], v[k]);
          }
          zlo = std::min(zlo, v[2]);
          zhi = std::max(zhi, v[2]);
        }
      }
  };
  extend(bounds, true);
  extend(also_visible, false);
  const double wx = (hi[0] - lo[0]) * (1 + 2 * margin), wy = (hi[1] - lo[1]) * (1 + 2 * margin);
  c.s_ = std::min(vp.w / std::max(wx, 1e-9), vp.h / std::max(wy, 1e-9));
  c.cx_ = vp.x + 0.5 * vp.w;
  c.cy_ = vp.y + 0.5 * vp.h;
  c.hz_ = 0.5 * (zhi - zlo) * 1.1 + 1e-3;
  c.centre_ = 0.5 * (lo[0] + hi[0]) * c.right_ + 0.5 * (lo[1] + hi[1]) * c.up_ +
              0.5 * (zlo + zhi) * c.back_;
  return c;
}

std::array<float, 16> Camera::viewProjection() const {
  // Pixel position px = cx + s (p - c).right, py = cy - s (p - c).up; then
  // ndc_x = 2 px / w - 1, ndc_y = 1 - 2 py / h, ndc_z = -(p - c).back / hz.
  const Vec3 rows[3] = {2 * s_ / w_ * right_, 2 * s_ / h_ * up_, -back_ / hz_};
  const double offs[3] = {2 * cx_ / w_ - 1, 1 - 2 * cy_ / h_, 0};
  std::array<float, 16> m{};
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) m[k * 4 + r] = static_cast<float>(rows[r][k]);
    m[12 + r] = static_cast<float>(offs[r] - SimTK::dot(rows[r], centre_));
  }
  m[15] = 1;
  return m;
}

SimTK::Vec2 Camera::project(const Vec3& p_G) const {
  const Vec3 d = p_G - centre_;
  return SimTK::Vec2(cx_ + s_ * SimTK::dot(d, right_), cy_ - s_ * SimTK::dot(d, up_));
}

}  // namespace shearer::viz
