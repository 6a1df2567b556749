#include "gear_profile.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "forces/constants.h"

namespace shearer::viz {
namespace {

/// Smallest tooth half-angle at the tip, as a fraction of the half-angle at the pitch
/// circle: a pointed tooth is drawn with this much land instead.
constexpr double kMinTipLand = 0.1;

double wrap(double x, double period) {
  double r = std::fmod(x, period);
  if (r < 0) r += period;
  return r >= period ? 0.0 : r;
}

double fracPart(double x) {
  return x - std::floor(x);
}

/// Distance of x from the nearest integer, in [0, 0.5].
double offInteger(double x) {
  const double f = fracPart(x);
  return std::min(f, 1.0 - f);
}

void check(const ToothForm& f) {
  if (f.z < 3) throw std::invalid_argument("gear: tooth number must be >= 3");
  if (!(f.module > 0)) throw std::invalid_argument("gear: module must be > 0 m");
  if (!(f.alpha > 0 && f.alpha <= kPi / 4))
    throw std::invalid_argument("gear: pressure angle must lie in (0, 45] deg");
  if (!(f.backlash >= 0) || f.backlash > 0.5)
    throw std::invalid_argument("gear: display backlash must lie in [0, 0.5] modules");
}

double baseRadiusOf(const ToothForm& f) {
  return pitchRadiusOf(f) * std::cos(f.alpha);
}

/// Pressure angle of the involute at radius rho >= r_b.
double rollAngleAt(double r_b, double rho) {
  return std::acos(std::min(1.0, r_b / rho));
}

/// Half the angular width of the involute-bounded shape (an external tooth, or the space of
/// an internal gear) whose half-width at the pitch circle is psi_p, at radius rho >= r_b.
double involuteHalfAngle(const ToothForm& f, double psi_p, double rho) {
  return psi_p + involute(f.alpha) - involute(rollAngleAt(baseRadiusOf(f), rho));
}

/// Half-angle at the pitch circle of an external tooth (thinned by the backlash) or of the
/// space of an internal gear (widened by it).
double pitchHalfAngle(const ToothForm& f) {
  const double r = pitchRadiusOf(f);
  const double j = 0.5 * f.backlash * f.module / r;
  return f.internal ? kPi / (2 * f.z) + j : kPi / (2 * f.z) - j;
}

/// Tip radius actually drawn: a pointed external tooth is cut back to a small land, and an
/// internal tip never lies inside the base circle (no involute there).
double drawnTipRadius(const ToothForm& f) {
  const double r_b = baseRadiusOf(f);
  if (f.internal) return std::max(pitchRadiusOf(f) - f.addendum * f.module, r_b * (1 + 1e-9));
  const double psi_p = pitchHalfAngle(f);
  double hi = pitchRadiusOf(f) + f.addendum * f.module;
  if (involuteHalfAngle(f, psi_p, hi) >= kMinTipLand * psi_p) return hi;
  double lo = std::max(r_b, pitchRadiusOf(f));
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (involuteHalfAngle(f, psi_p, mid) >= kMinTipLand * psi_p ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

double pitchRadiusOf(const ToothForm& f) {
  return 0.5 * f.module * f.z;
}

double tipRadius(const ToothForm& f) {
  return drawnTipRadius(f);
}

double rootRadius(const ToothForm& f) {
  const double r = pitchRadiusOf(f);
  return f.internal ? r + f.dedendum * f.module : r - f.dedendum * f.module;
}

double involute(double a) {
  return std::tan(a) - a;
}

ToothLevels toothLevels(const ToothForm& f, int flank_levels) {
  check(f);
  if (flank_levels < 2) throw std::invalid_argument("gear: flank_levels must be >= 2");
  const double r_b = baseRadiusOf(f);
  const double r_tip = drawnTipRadius(f);
  const double r_root = rootRadius(f);
  const double psi_p = pitchHalfAngle(f);
  if (!f.internal && r_root <= 0)
    throw std::invalid_argument("gear: root circle at or below the centre (too few teeth)");
  // Material half-angle at radius rho on the involute part.
  auto halfAngle = [&](double rho) {
    const double psi = involuteHalfAngle(f, psi_p, rho);
    return f.internal ? kPi / f.z - psi : psi;
  };
  ToothLevels L;
  // Involute from `from` to `to`, spaced evenly in the roll parameter sqrt(rho^2/r_b^2 - 1),
  // which puts more points where the involute bends most, near the base circle.
  auto addInvolute = [&](double from, double to) {
    const double t0 = std::sqrt(std::max(0.0, from * from / (r_b * r_b) - 1));
    const double t1 = std::sqrt(std::max(0.0, to * to / (r_b * r_b) - 1));
    for (int i = 0; i < flank_levels; ++i) {
      const double t = t0 + (t1 - t0) * i / (flank_levels - 1);
      const double rho = i == 0 ? from : (i == flank_levels - 1 ? to : r_b * std::sqrt(1 + t * t));
      L.radius.push_back(rho);
      L.half_angle.push_back(halfAngle(std::max(rho, r_b)));
    }
  };
  if (f.internal) {
    addInvolute(r_root, r_tip);
  } else {
    if (r_root < r_b) {
      // Radial flank below the base circle.
      L.radius.push_back(r_root);
      L.half_angle.push_back(halfAngle(r_b));
    }
    addInvolute(std::max(r_root, r_b), r_tip);
  }
  for (double a : L.half_angle)
    if (!(a > 0) || a >= kPi / f.z)
      throw std::invalid_argument("gear: tooth form degenerates (z = " + std::to_string(f.z) +
                                  ", check module, pressure angle and backlash)");
  return L;
}

std::vector<Point2> gearOutline(const ToothForm& f, int flank_levels, int arc_points) {
  const ToothLevels L = toothLevels(f, flank_levels);
  const int n = static_cast<int>(L.radius.size());
  std::vector<Point2> out;
  out.reserve(static_cast<std::size_t>(f.z) * (2 * n + 2 * arc_points));
  auto polar = [&](double rho, double a) { out.push_back({rho * std::cos(a), rho * std::sin(a)}); };
  const double pitch = kTwoPi / f.z;
  for (int k = 0; k < f.z; ++k) {
    const double c = k * pitch;
    for (int i = 0; i < n; ++i) polar(L.radius[i], c - L.half_angle[i]);
    const double tip = L.half_angle[n - 1];
    for (int a = 1; a <= arc_points; ++a)
      polar(L.radius[n - 1], c - tip + 2 * tip * a / (arc_points + 1));
    for (int i = n - 1; i >= 0; --i) polar(L.radius[i], c + L.half_angle[i]);
    const double a0 = c + L.half_angle[0], a1 = c + pitch - L.half_angle[0];
    for (int a = 1; a <= arc_points; ++a) polar(L.radius[0], a0 + (a1 - a0) * a / (arc_points + 1));
  }
  return out;
}

double toothHalfAngleAt(const ToothForm& f, double rho) {
  check(f);
  const double r_tip = drawnTipRadius(f), r_root = rootRadius(f);
  const double r_b = baseRadiusOf(f);
  const double psi_p = pitchHalfAngle(f);
  if (f.internal) {
    if (rho < r_tip) return 0;
    if (rho > r_root) return kPi / f.z;
    return kPi / f.z - involuteHalfAngle(f, psi_p, std::max(rho, r_b));
  }
  if (rho > r_tip) return 0;
  if (rho < r_root) return kPi / f.z;
  return involuteHalfAngle(f, psi_p, std::max(rho, r_b));
}

double externalMatePhase(int z_1, double theta1, int z_2, double beta) {
  // Tooth phase of a gear at direction d: f = frac((d - theta0) z / 2 pi), 0 at a tooth
  // centre. Rolling keeps f_1 + f_2 (the pitch point moves the opposite way round each
  // gear), and a tooth faces a space when f_1 + f_2 = 1/2.
  const double f1 = fracPart((beta - theta1) * z_1 / kTwoPi);
  return wrap(beta + kPi - kTwoPi / z_2 * (0.5 - f1), kTwoPi / z_2);
}

double internalMatePhase(int z_p, double theta_p, int z_r, double phi) {
  // The pitch point lies in direction phi from both centres; rolling keeps f_p - f_r, and a
  // ring tooth faces a pinion space when f_p - f_r = 1/2.
  const double fp = fracPart((phi - theta_p) * z_p / kTwoPi);
  return wrap(phi - kTwoPi / z_r * (fp - 0.5), kTwoPi / z_r);
}

double externalMeshMismatch(int z_1, double theta1, int z_2, double theta2, double beta) {
  const double f1 = (beta - theta1) * z_1 / kTwoPi;
  const double f2 = (beta + kPi - theta2) * z_2 / kTwoPi;
  return offInteger(f1 + f2 - 0.5);
}

double internalMeshMismatch(int z_p, double theta_p, int z_r, double theta_r, double phi) {
  const double fp = (phi - theta_p) * z_p / kTwoPi;
  const double fr = (phi - theta_r) * z_r / kTwoPi;
  return offInteger(fp - fr - 0.5);
}

}  // namespace shearer::viz
