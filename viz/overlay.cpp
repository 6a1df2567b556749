#include "overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "forces/constants.h"

namespace shearer::viz {
namespace {

/// Height of the chart strip at the bottom, as a fraction of the image height.
constexpr double kChartStrip = 0.25;

// Panels are opaque: the renderer leaves their area a plain colour, so nothing shows through.
const Rgba kPanel{0.21f, 0.23f, 0.26f, 1};
const Rgba kWhite{1, 1, 1, 1};
const Rgba kDim{0.78f, 0.82f, 0.88f, 1};
const Rgba kAlarm{1.0f, 0.42f, 0.36f, 1};
const Rgba kChartBg{0.97f, 0.975f, 0.98f, 1};
const Rgba kInk{0.12f, 0.13f, 0.16f, 1};
const Rgba kGrid{0.55f, 0.58f, 0.62f, 0.35f};
const Rgba kCurrent{0.10f, 0.35f, 0.80f, 1};
const Rgba kLoad{0.80f, 0.42f, 0.05f, 1};
const Rgba kLimit{0.85f, 0.10f, 0.10f, 1};

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// The smallest "nice" number (1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times a power of ten) >= x.
double niceCeil(double x) {
  if (!(x > 0)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0})
    if (m * p >= x * (1 - 1e-12)) return m * p;
  return 10 * p;
}

/// A tick step giving about `n` intervals over `span`.
double tickStep(double span, int n) {
  const double raw = span / n;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

Rgba heatColor(double x) {
  // The same map as the renderer's fragment shader.
  const double a[3] = {1.0, 0.92, 0.25}, b[3] = {1.0, 0.48, 0.05}, c[3] = {0.80, 0.05, 0.05};
  Rgba r;
  float* out[3] = {&r.r, &r.g, &r.b};
  for (int k = 0; k < 3; ++k)
    *out[k] = static_cast<float>(x < 0.5 ? a[k] + (b[k] - a[k]) * 2 * x
                                         : b[k] + (c[k] - b[k]) * (2 * x - 1));
  return r;
}

}  // namespace

Overlay makeOverlay(const DriveTrain& train, const SimTK::State& s, const std::string& phase,
                    double i_allow_A) {
  Overlay o;
  o.t = s.getTime();
  o.n_motor_rpm = train.getMotorSpeed(s) * kRpmPerRadPerS;
  o.n_drum_rpm = train.getDrumSpeed(s) * kRpmPerRadPerS;
  o.M_d_kNm = train.calcCuttingTorque(s) / 1000.0;
  o.i_rms_A = train.getFilteredRmsCurrent(s);
  o.i_allow_A = std::isnan(i_allow_A) ? train.getModel().motor.I_rated : i_allow_A;
  o.phase = phase;
  return o;
}

struct OverlayPainter::Chart {
  std::string title;
  const std::vector<double>* y;
  Rgba color;
  double limit;  ///< drawn as a dashed line (NaN: none)
  std::string limit_label;
  std::string unavailable;
};

OverlayPainter::OverlayPainter(int width, int height, std::string title, double t0, double t1,
                               double window, double slowdown, bool inset)
    : w_(width),
      h_(height),
      lay_(overlayLayout(width, height)),
      title_(std::move(title)),
      t0_(t0),
      t1_(t1),
      window_(window),
      slowdown_(slowdown),
      inset_(inset) {
  const double s = height / 720.0;
  big_ = std::make_unique<TextRenderer>(fontPath("sans-bold"), std::max(8, int(26 * s)));
  text_ = std::make_unique<TextRenderer>(fontPath("sans"), std::max(7, int(17 * s)));
  small_ = std::make_unique<TextRenderer>(fontPath("sans"), std::max(6, int(13 * s)));
  mono_ = std::make_unique<TextRenderer>(fontPath("mono"), std::max(7, int(18 * s)));
}

OverlayPainter::~OverlayPainter() = default;

OverlayLayout overlayLayout(int width, int height) {
  const double s = height / 720.0;
  const int m = int(14 * s), gap = int(10 * s);
  OverlayLayout L;
  const int strip = static_cast<int>(kChartStrip * height);
  L.charts = {m, height - strip + int(8 * s), width - 2 * m, strip - int(18 * s)};
  const int col_w = static_cast<int>(0.3 * width) - m;
  const int col_x = width - m - col_w;
  L.signals = {col_x, m, col_w, int(188 * s)};
  L.key = {col_x, L.signals.y + L.signals.h + gap, col_w, int(92 * s)};
  const int inset_y = L.key.y + L.key.h + gap;
  L.inset = {col_x, inset_y, col_w, std::max(1, L.charts.y - gap - inset_y)};
  L.view = {0, 0, std::max(1, col_x - gap), std::max(1, height - strip)};
  return L;
}

void OverlayPainter::paint(Image& img, const Overlay& o) {
  const double s = h_ / 720.0;
  const double t = o.t;
  t_.push_back(t);
  i_rms_.push_back(o.i_rms_A);
  M_d_.push_back(o.M_d_kNm);
  if (!std::isnan(o.i_allow_A)) i_allow_ = o.i_allow_A;
  const int pad = int(12 * s), line = int(26 * s);

  // Signals panel.
  const Viewport& P = lay_.signals;
  img.fillRect(P.x, P.y, P.x + P.w, P.y + P.h, kPanel);
  const std::string time = "t = " + fmt("%.4f", t) + " s";
  const std::string slow = slowdown_ == 1 ? "real time" : "slow motion ×" + fmt("%g", slowdown_);
  int y = P.y + pad + big_->ascent();
  const int after = big_->draw(img, P.x + pad, y, time, kWhite);
  small_->draw(img, after + pad, y, slow, kDim);
  y += int(8 * s);
  auto value = [&](const char* label, const char* f, double v, const char* unit) {
    return std::string(label) + (std::isnan(v) ? std::string("       -") : fmt(f, v)) + " " + unit;
  };
  std::string current = value("i_rms ", "%8.1f", o.i_rms_A, "A");
  if (!std::isnan(o.i_rms_A) && !std::isnan(i_allow_)) current += fmt(" / %.0f A", i_allow_);
  const bool over = !std::isnan(o.i_rms_A) && !std::isnan(i_allow_) && o.i_rms_A > i_allow_;
  const std::pair<std::string, Rgba> rows[] = {
      {value("motor ", "%8.1f", o.n_motor_rpm, "r/min"), kWhite},
      {value("drum  ", "%8.2f", o.n_drum_rpm, "r/min"), kWhite},
      {value("load  ", "%8.1f", o.M_d_kNm, "kN·m"), kWhite},
      {current, over ? kAlarm : kWhite}};
  for (const auto& r : rows) {
    y += line;
    mono_->draw(img, P.x + pad, y, r.first, r.second);
  }
  if (!o.phase.empty()) {
    y += line;
    std::string phase = "phase: " + o.phase;
    while (phase.size() > 1 && text_->width(phase) > P.w - 2 * pad) phase.pop_back();
    text_->draw(img, P.x + pad, y, phase, kDim);
  }

  // Title and mesh-force colour key.
  const Viewport& K = lay_.key;
  img.fillRect(K.x, K.y, K.x + K.w, K.y + K.h, kPanel);
  int ty = K.y + pad + text_->ascent();
  text_->draw(img, K.x + pad, ty, title_, kWhite);
  ty += int(12 * s) + small_->pixelSize();
  small_->draw(img, K.x + pad, ty, "mesh force / operating value", kDim);
  const int key_w = K.w - 2 * pad, key_h = int(10 * s);
  const int kx0 = K.x + pad, ky0 = ty + int(6 * s);
  for (int x = 0; x < key_w; ++x)
    img.fillRect(kx0 + x, ky0, kx0 + x + 1, ky0 + key_h, heatColor(double(x) / (key_w - 1)));
  for (int k = 0; k <= 2; ++k) {
    const std::string l = std::to_string(k);
    const int lx = std::clamp(kx0 + k * (key_w - 1) / 2 - small_->width(l) / 2, kx0,
                              kx0 + key_w - small_->width(l));
    small_->draw(img, lx, ky0 + key_h + small_->ascent() + int(4 * s), l, kDim);
  }

  // Frame and label of the overview.
  const Viewport& I = lay_.inset;
  if (inset_) {
    const Rgba frame{0.08f, 0.10f, 0.14f, 0.9f};
    const int bw = std::max(1, int(2 * s));
    img.fillRect(I.x, I.y, I.x + I.w, I.y + bw, frame);
    img.fillRect(I.x, I.y + I.h - bw, I.x + I.w, I.y + I.h, frame);
    img.fillRect(I.x, I.y, I.x + bw, I.y + I.h, frame);
    img.fillRect(I.x + I.w - bw, I.y, I.x + I.w, I.y + I.h, frame);
    small_->draw(img, I.x + pad / 2, I.y + pad / 2 + small_->ascent(), "whole train", kInk);
  }

  // Strip charts.
  const Viewport& C = lay_.charts;
  const int cgap = int(14 * s);
  const int cw = (C.w - cgap) / 2;
  const Chart current_chart{"RMS current i_rms, A",
                            &i_rms_,
                            kCurrent,
                            i_allow_,
                            std::isnan(i_allow_) ? "" : fmt("allowable %.0f A", i_allow_),
                            "no machine model (ideal drive)"};
  const Chart load{
      "drum load M_d, kN·m", &M_d_, kLoad, std::numeric_limits<double>::quiet_NaN(), "", "no load"};
  drawChart(img, current_chart, C.x, C.y, C.x + cw, C.y + C.h, t);
  drawChart(img, load, C.x + cw + cgap, C.y, C.x + C.w, C.y + C.h, t);
}

void OverlayPainter::drawChart(Image& img, const Chart& c, int x0, int y0, int x1, int y1,
                               double t_now) {
  const double s = h_ / 720.0;
  img.fillRect(x0, y0, x1, y1, kChartBg);
  const int pad = int(8 * s);
  small_->draw(img, x0 + pad, y0 + pad + small_->ascent(), c.title, kInk);
  // Plot area.
  const int ax0 = x0 + pad + small_->width("0000.0") + pad, ax1 = x1 - pad;
  const int ay0 = y0 + 2 * pad + small_->pixelSize(), ay1 = y1 - pad - small_->pixelSize() - pad;
  if (ax1 <= ax0 + 10 || ay1 <= ay0 + 10) return;
  double ta = t0_, tb = t1_;
  if (!std::isfinite(t1_)) {
    ta = std::max(t0_, t_now - window_);
    tb = ta + window_;
  }
  if (!(tb > ta)) tb = ta + 1e-3;
  const std::vector<double>& y = *c.y;
  double ymax = 0;
  bool any = false;
  for (double v : y)
    if (std::isfinite(v)) {
      ymax = std::max(ymax, v);
      any = true;
    }
  if (!std::isnan(c.limit)) ymax = std::max(ymax, 1.15 * c.limit);
  ymax = niceCeil(1.08 * ymax);
  const double ymin = 0;
  auto X = [&](double tv) { return float(ax0 + (tv - ta) / (tb - ta) * (ax1 - ax0)); };
  auto Y = [&](double v) { return float(ay1 - (v - ymin) / (ymax - ymin) * (ay1 - ay0)); };
  // Grid and labels.
  for (int k = 0; k <= 2; ++k) {
    const double v = ymin + (ymax - ymin) * k / 2;
    img.polyline({float(ax0), float(ax1)}, {Y(v), Y(v)}, 1.0f, kGrid);
    const std::string l = fmt(ymax >= 100 ? "%.0f" : "%.1f", v);
    small_->draw(img, ax0 - pad / 2 - small_->width(l), int(Y(v)) + small_->ascent() / 2, l, kInk);
  }
  const double step = tickStep(tb - ta, 5);
  for (double tv = std::ceil(ta / step - 1e-9) * step; tv <= tb + 1e-9; tv += step) {
    img.polyline({X(tv), X(tv)}, {float(ay0), float(ay1)}, 1.0f, kGrid);
    const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
    const std::string l = fmt(("%." + std::to_string(decimals) + "f s").c_str(),
                              std::abs(tv) < 0.5 * step ? 0.0 : tv);
    const int lx = std::min(int(X(tv)) - small_->width(l) / 2, x1 - pad / 2 - small_->width(l));
    small_->draw(img, lx, ay1 + pad + small_->ascent(), l, kInk);
  }
  if (!std::isnan(c.limit)) {
    img.dashedHLine(float(ax0), float(ax1), Y(c.limit), 1.6f * float(s), 7 * float(s), kLimit);
    small_->draw(img, ax0 + pad, int(Y(c.limit)) + small_->ascent() + int(4 * s), c.limit_label,
                 kLimit);
  }
  if (!any) {
    small_->draw(img, (ax0 + ax1 - small_->width(c.unavailable)) / 2, (ay0 + ay1) / 2,
                 c.unavailable, kInk);
    return;
  }
  // The trace, broken at missing samples.
  std::vector<float> xs, ys;
  auto flush = [&]() {
    if (xs.size() == 1) {
      xs.push_back(xs[0] + 0.5f);
      ys.push_back(ys[0]);
    }
    img.polyline(xs, ys, 2.0f * float(s), c.color);
    xs.clear();
    ys.clear();
  };
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i]) || t_[i] < ta || t_[i] > tb) {
      if (!xs.empty()) flush();
      continue;
    }
    xs.push_back(X(t_[i]));
    ys.push_back(Y(std::clamp(y[i], ymin, ymax)));
  }
  if (!xs.empty()) {
    const float lx = xs.back(), ly = ys.back();
    flush();
    img.polyline({lx - 0.1f, lx + 0.1f}, {ly, ly}, 7.0f * float(s), c.color);
  }
}

}  // namespace shearer::viz
