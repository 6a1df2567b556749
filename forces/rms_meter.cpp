#include "forces/rms_meter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "forces/constants.h"
#include "forces/param_checks.h"

namespace shearer {

namespace {

constexpr const char* kOwner = "RMS meter";
// Largest window the meter will allocate (80 MB of history would be a setup error).
constexpr long kMaxWindowSamples = 10000000;

}  // namespace

ButterworthLowPass::ButterworthLowPass(double f_c, double T) {
  const double zeta = 1.0 / std::sqrt(2.0);
  const double w_n = kTwoPi * f_c;
  const double sigma = zeta * w_n;
  const double w_d = w_n * std::sqrt(1.0 - zeta * zeta);
  const double e = std::exp(-sigma * T);
  const double s = std::sin(w_d * T), c = std::cos(w_d * T);
  phi11_ = e * (c + sigma * s / w_d);
  phi12_ = e * s / w_d;
  phi21_ = -e * w_n * w_n * s / w_d;
  phi22_ = e * (c - sigma * s / w_d);
  gamma1_ = 1.0 - phi11_;
  gamma2_ = -phi21_;
}

double ButterworthLowPass::step(double r) {
  const double y = phi11_ * y_ + phi12_ * yd_ + gamma1_ * r;
  yd_ = phi21_ * y_ + phi22_ * yd_ + gamma2_ * r;
  y_ = y;
  return y_;
}

void RmsMeterParams::validate() const {
  checks::requirePositive(kOwner, "sample period T_sample", "s", T_sample);
  checks::requirePositive(kOwner, "lowest frequency f_min", "Hz", f_min);
  checks::requirePositive(kOwner, "fixed window T_window_fixed", "s", T_window_fixed);
  checks::requirePositive(kOwner, "filter corner f_filter", "Hz", f_filter);
  if (T_window_fixed < T_sample)
    throw std::invalid_argument("RMS meter: fixed window T_window_fixed must be >= T_sample = " +
                                checks::formatValue(T_sample) + " s, got " +
                                checks::formatValue(T_window_fixed));
  const double n = std::max(1.0 / (f_min * T_sample), T_window_fixed / T_sample);
  if (n > kMaxWindowSamples)
    throw std::invalid_argument("RMS meter: window of " + checks::formatValue(n) +
                                " samples is too long; raise f_min (got " +
                                checks::formatValue(f_min) + " Hz) or T_sample (got " +
                                checks::formatValue(T_sample) + " s)");
}

RmsMeter::RmsMeter(const RmsMeterParams& params) : params_(params) {
  params_.validate();
  const long n_freq = static_cast<long>(std::ceil(1.0 / (params_.f_min * params_.T_sample)));
  const long n_fixed = std::lround(params_.T_window_fixed / params_.T_sample);
  max_window_ = static_cast<int>(std::max({n_freq, n_fixed, 1L}));
  filter_ = ButterworthLowPass(params_.f_filter, params_.T_sample);
  reset();
}

void RmsMeter::reset() {
  cumulative_.assign(static_cast<size_t>(max_window_) + 1, 0.0);
  count_ = 0;
  total_ = 0;
  filter_.settle(0);
  window_rms_ = 0;
  window_length_ = 0;
}

int RmsMeter::windowFor(double f_est) const {
  const double f = std::abs(f_est);
  long n;
  if (std::isfinite(f) && f >= params_.f_min)
    n = std::lround(1.0 / (f * params_.T_sample));
  else
    n = std::lround(params_.T_window_fixed / params_.T_sample);
  return static_cast<int>(std::clamp(n, 1L, static_cast<long>(max_window_)));
}

void RmsMeter::addSample(double x, double f_est) {
  const long ring = static_cast<long>(cumulative_.size());
  total_ += x * x;
  cumulative_[count_ % ring] = total_;
  ++count_;
  const long n = std::min<long>(windowFor(f_est), count_);
  const double oldest = count_ > n ? cumulative_[(count_ - 1 - n) % ring] : 0.0;
  window_rms_ = std::sqrt(std::max(0.0, (total_ - oldest) / n));
  window_length_ = static_cast<int>(n);
  filter_.step(window_rms_);
  // Keep the running sums small on long runs: once per lap of the ring, subtract the oldest
  // sum still needed from every entry (window sums are differences, so they do not change).
  if (count_ % ring == 0 && count_ >= 2 * ring) {
    const double base = cumulative_[count_ % ring];
    for (double& c : cumulative_) c -= base;
    total_ -= base;
  }
}

void RmsMeter::preload(double amplitude, double f, double phase_now) {
  reset();
  const double w = kTwoPi * f;
  const long ring = static_cast<long>(cumulative_.size());
  for (long n = ring - 1; n >= 0; --n) {
    const double x = amplitude * std::cos(-w * n * params_.T_sample + phase_now);
    total_ += x * x;
    cumulative_[count_ % ring] = total_;
    ++count_;
  }
  const long len = windowFor(f);
  const double oldest = cumulative_[(count_ - 1 - len) % ring];
  window_rms_ = std::sqrt(std::max(0.0, (total_ - oldest) / len));
  window_length_ = static_cast<int>(len);
  filter_.settle(window_rms_);
}

}  // namespace shearer
