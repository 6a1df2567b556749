#include "analysis/order_tracking.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "analysis/stft.h"
#include "forces/constants.h"

namespace shearer {
namespace {

// Angle steps are counted with this slack (in steps), so that a run of exactly R
// revolutions keeps its last grid point although theta carries round-off.
constexpr double kStepSlack = 1e-9;

void requireSamplesPerRev(const char* who, int samples_per_rev) {
  if (samples_per_rev < 2)
    throw std::invalid_argument(std::string(who) + ": samples_per_rev must be at least 2, got " +
                                std::to_string(samples_per_rev));
}

void requireFinite(const char* who, const std::vector<double>& x, int samples_per_rev) {
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw std::invalid_argument(std::string(who) + ": sample " + std::to_string(i) + " (" +
                                  std::to_string(static_cast<double>(i) / samples_per_rev) +
                                  " rev) is not finite");
}

// computeStft() on angle-domain samples; its messages speak of seconds and Hz, so they are
// prefixed with the caller's name.
Stft angleStft(const char* who, const std::vector<double>& x, int samples_per_rev,
               const StftOptions& o) {
  try {
    return computeStft(x, samples_per_rev, 0.0, o);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(who) + ": " + e.what() +
                                " (here s means rev and Hz means orders)");
  }
}

// Value of y at the fractional index c of a uniformly indexed sequence.
double atIndex(const std::vector<double>& y, double c) {
  const std::size_t i = static_cast<std::size_t>(std::floor(c));
  if (i + 1 >= y.size()) return y.back();
  const double u = c - static_cast<double>(i);
  return y[i] + u * (y[i + 1] - y[i]);
}

}  // namespace

AngleResampled resampleAtAngle(const std::vector<double>& t, const std::vector<double>& x,
                               const std::vector<double>& theta, int samples_per_rev) {
  constexpr const char* who = "resampleAtAngle";
  if (t.size() != x.size() || theta.size() != x.size())
    throw std::invalid_argument(std::string(who) + ": sizes differ: t has " +
                                std::to_string(t.size()) + ", x " + std::to_string(x.size()) +
                                " and theta " + std::to_string(theta.size()) + " samples");
  requireSamplesPerRev(who, samples_per_rev);
  if (x.size() < 2)
    throw std::invalid_argument(std::string(who) + ": need at least 2 samples, got " +
                                std::to_string(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(t[i]) || !std::isfinite(x[i]) || !std::isfinite(theta[i]))
      throw std::invalid_argument(std::string(who) + ": sample " + std::to_string(i) +
                                  " has a value that is not finite");
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1]))
      throw std::invalid_argument(std::string(who) +
                                  ": time is not strictly increasing at sample " +
                                  std::to_string(i) + " (t = " + std::to_string(t[i]) + " s)");
  const double dir = theta.back() >= theta.front() ? 1.0 : -1.0;
  std::vector<double> phi(theta.size());
  for (std::size_t i = 0; i < theta.size(); ++i) phi[i] = dir * (theta[i] - theta.front());
  for (std::size_t i = 1; i < phi.size(); ++i)
    if (!(phi[i] > phi[i - 1]))
      throw std::invalid_argument(std::string(who) +
                                  ": shaft angle is not strictly monotonic at sample " +
                                  std::to_string(i) + " (t = " + std::to_string(t[i]) +
                                  " s, theta = " + std::to_string(theta[i]) + " rad after " +
                                  std::to_string(theta[i - 1]) + " rad)");
  const double revs = phi.back() / kTwoPi;
  if (revs + kStepSlack / samples_per_rev < 1.0)
    throw std::invalid_argument(std::string(who) + ": the run covers " + std::to_string(revs) +
                                " rev, less than one revolution");

  const double step = kTwoPi / samples_per_rev;
  const std::size_t m = static_cast<std::size_t>(std::floor(phi.back() / step + kStepSlack)) + 1;
  AngleResampled r;
  r.samples_per_rev = samples_per_rev;
  r.x.reserve(m);
  r.rev.reserve(m);
  r.t.reserve(m);
  std::size_t i = 0;  // segment [phi[i], phi[i + 1]] holding the grid angle
  for (std::size_t j = 0; j < m; ++j) {
    const double p = std::min(static_cast<double>(j) * step, phi.back());
    while (i + 2 < phi.size() && phi[i + 1] < p) ++i;
    const double u = std::min(1.0, (p - phi[i]) / (phi[i + 1] - phi[i]));
    r.x.push_back(x[i] + u * (x[i + 1] - x[i]));
    r.t.push_back(t[i] + u * (t[i + 1] - t[i]));
    r.rev.push_back(static_cast<double>(j) / samples_per_rev);
  }
  return r;
}

OrderSpectrum orderSpectrum(const std::vector<double>& x, int samples_per_rev,
                            const OrderSpectrumOptions& options) {
  constexpr const char* who = "orderSpectrum";
  requireSamplesPerRev(who, samples_per_rev);
  const std::size_t spr = static_cast<std::size_t>(samples_per_rev);
  if (x.size() < spr)
    throw std::invalid_argument(std::string(who) + ": signal has " + std::to_string(x.size()) +
                                " samples, less than one revolution of " + std::to_string(spr));
  requireFinite(who, x, samples_per_rev);
  const std::size_t revolutions = x.size() / spr;
  const std::vector<double> whole(x.begin(), x.begin() + revolutions * spr);
  StftOptions o;
  o.window_s = static_cast<double>(revolutions);
  o.overlap = 0;
  o.f_min = options.min_order;
  o.f_max = options.max_order;
  o.window = options.window;
  o.remove_mean = options.remove_mean;
  const Stft s = angleStft(who, whole, samples_per_rev, o);
  OrderSpectrum out;
  out.order = s.f;
  out.amp.assign(s.amp.front().begin(), s.amp.front().end());
  out.revolutions = static_cast<int>(revolutions);
  out.d_order = 1.0 / static_cast<double>(revolutions);
  return out;
}

OrderMap orderMap(const AngleResampled& r, const OrderMapOptions& options) {
  constexpr const char* who = "orderMap";
  requireSamplesPerRev(who, r.samples_per_rev);
  if (r.t.size() != r.x.size() || r.rev.size() != r.x.size())
    throw std::invalid_argument(std::string(who) + ": x, rev and t differ in size");
  if (!(options.frame_revs > 0.0) || !std::isfinite(options.frame_revs))
    throw std::invalid_argument(std::string(who) + ": frame_revs must be positive, got " +
                                std::to_string(options.frame_revs) + " rev");
  const double spr = r.samples_per_rev;
  const long n = std::lround(options.frame_revs * spr);
  if (n < 2)
    throw std::invalid_argument(std::string(who) + ": frame_revs * samples_per_rev = " +
                                std::to_string(n) + " samples, need at least 2");
  if (r.x.size() < static_cast<std::size_t>(n))
    throw std::invalid_argument(std::string(who) + ": signal has " + std::to_string(r.x.size()) +
                                " samples, shorter than one frame of " + std::to_string(n));
  requireFinite(who, r.x, r.samples_per_rev);
  StftOptions o;
  o.window_s = static_cast<double>(n) / spr;
  o.overlap = options.overlap;
  o.f_min = options.min_order;
  o.f_max = options.max_order;
  o.window = options.window;
  o.remove_mean = options.remove_mean;
  const Stft s = angleStft(who, r.x, r.samples_per_rev, o);

  OrderMap m;
  m.order = s.f;
  m.d_order = spr / static_cast<double>(n);
  const double half = 0.5 * static_cast<double>(n - 1);
  for (std::size_t j = 0; j < s.t.size(); ++j) {
    // computeStft's frame time is the centre sample index over the rate: here an angle, rev.
    const double centre = s.t[j] * spr;
    const long first = std::lround(centre - half);
    const long last = first + n - 1;
    const double span_rev = static_cast<double>(n - 1) / spr;
    m.rev.push_back(s.t[j]);
    m.t.push_back(atIndex(r.t, centre));
    m.speed_rev_s.push_back(span_rev / (r.t[last] - r.t[first]));
    m.amp.emplace_back(s.amp[j].begin(), s.amp[j].end());
  }
  return m;
}

}  // namespace shearer
