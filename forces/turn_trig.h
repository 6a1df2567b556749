// The sine and cosine of an angle given in turns (cycles): sin(2 pi u), cos(2 pi u).
//
// A gear mesh's profile error is a sinusoid of its mesh-cycle coordinate xi, which grows to
// thousands of cycles in a run. std::sin(2 pi xi) rounds 2 pi xi first (an absolute error of
// about 1e-12 rad at xi = 3000) and then reduces the argument modulo 2 pi, with a switch of
// the rounding mode on every call. Here the argument is reduced in turns, where the reduction
// is exact (u - k/4 for the nearest quarter turn k/4 is representable), and the sine and
// cosine of the remaining |x| <= pi/4 come from their Taylor series, truncated where the next
// term is below 1e-19 of the result: correct to a few ulps for every u, and periodic to the
// last bit (u and u + n give the same values when both are exact).
#pragma once

#include <cmath>

namespace shearer {

/// sin(2 pi u) and cos(2 pi u), -.
struct SinCos {
  double sin, cos;
};

namespace turn_trig {

/// Taylor coefficients of sin(x) / x and cos(x) in powers of x^2: (-1)^k / (2k + 1)! and
/// (-1)^k / (2k)!. The first term left out is below 1e-19 of the result at |x| = pi/4.
constexpr double kSin[] = {1.0,
                           -1.0 / 6,
                           1.0 / 120,
                           -1.0 / 5040,
                           1.0 / 362880,
                           -1.0 / 39916800,
                           1.0 / 6227020800,
                           -1.0 / 1307674368000,
                           1.0 / 355687428096000,
                           -1.0 / 121645100408832000};
constexpr double kCos[] = {1.0,
                           -0.5,
                           1.0 / 24,
                           -1.0 / 720,
                           1.0 / 40320,
                           -1.0 / 3628800,
                           1.0 / 479001600,
                           -1.0 / 87178291200,
                           1.0 / 20922789888000,
                           -1.0 / 6402373705728000};

/// sum_k c[k] y^k by Horner's rule.
template <int N>
double horner(const double (&c)[N], double y) {
  double r = c[N - 1];
  for (int k = N - 2; k >= 0; --k) r = c[k] + y * r;
  return r;
}

}  // namespace turn_trig

/// sin(2 pi u) and cos(2 pi u) for an angle u in turns (finite), to a few ulps.
inline SinCos sinCosTurns(double u) {
  const double k = std::nearbyint(4.0 * u);  // nearest quarter turn
  const double r = u - 0.25 * k;             // exact, |r| <= 1/8 turn
  const double x = 6.283185307179586476925 * r;
  const double x2 = x * x;
  const double s = x * turn_trig::horner(turn_trig::kSin, x2);
  const double c = turn_trig::horner(turn_trig::kCos, x2);
  // The quarter turns k mod 4 rotate (sin, cos).
  const long q = static_cast<long>(k - 4.0 * std::floor(0.25 * k));
  switch (q) {
    case 1:
      return {c, -s};
    case 2:
      return {-s, -c};
    case 3:
      return {-c, s};
    default:
      return {s, c};
  }
}

}  // namespace shearer
