#include "forces/cutting_law.h"

#include <algorithm>
#include <cmath>

#include "forces/constants.h"
#include "forces/param_checks.h"

namespace shearer {
namespace {

/// Owner named in every parameter message of the laws.
const char* const kOwner = "cutting law";

}  // namespace

double CompressiveStrength::at(double sigma_t) const {
  const double r1 = sigma_c1 / sigma_t1;
  if (sigma_t1 == sigma_t2) return r1 * sigma_t;
  const double r2 = sigma_c2 / sigma_t2;
  const double lo = std::min(sigma_t1, sigma_t2), hi = std::max(sigma_t1, sigma_t2);
  const double f = (std::clamp(sigma_t, lo, hi) - sigma_t1) / (sigma_t2 - sigma_t1);
  return (r1 + f * (r2 - r1)) * sigma_t;
}

void CuttingLawParams::validate() const {
  switch (law) {
    case CuttingLaw::Goktan:
      return;
    case CuttingLaw::Evans:
      if (!(theta_tip > 0 && theta_tip < kPi))
        checks::reject(kOwner, "cone tip angle theta must be in (0, pi) rad", theta_tip);
      checks::requirePositive(kOwner, "tensile strength of seam 1", "Pa", sigma_c.sigma_t1);
      checks::requirePositive(kOwner, "compressive strength of seam 1", "Pa", sigma_c.sigma_c1);
      checks::requirePositive(kOwner, "tensile strength of seam 2", "Pa", sigma_c.sigma_t2);
      checks::requirePositive(kOwner, "compressive strength of seam 2", "Pa", sigma_c.sigma_c2);
      return;
    case CuttingLaw::Power:
      if (!(a > 0 && a <= 4)) checks::reject(kOwner, "power exponent a must be in (0, 4]", a);
      checks::requirePositive(kOwner, "reference depth h_r", "m", h_r);
      return;
  }
}

double goktanAngle(double alpha_a, double psi) {
  return 0.5 * (0.5 * kPi - alpha_a) + psi;
}

double goktanAngleFactor(double alpha_a, double psi) {
  const double x = goktanAngle(alpha_a, psi);
  const double sx = std::sin(x);
  return 4.0 * kPi * sx * sx / std::cos(x);
}

double goktanPickForce(double sigma_t, double h, double alpha_a, double psi) {
  const double x = goktanAngle(alpha_a, psi);
  const double sx = std::sin(x);
  return 4.0 * kPi * sigma_t * h * h * sx * sx / std::cos(x);
}

double evansPeakPickForce(double sigma_t, double sigma_c, double h, double theta) {
  if (!(sigma_c > 0)) return 0.0;
  const double c = std::cos(0.5 * theta);
  return 16.0 * kPi * sigma_t * sigma_t * h * h / (sigma_c * c * c);
}

double powerPickForce(double sigma_t, double h, double G, double h_r, double a) {
  if (!(h > 0)) return 0.0;
  return G * sigma_t * h_r * h_r * std::pow(h / h_r, a);
}

double pickForce(const CuttingLawParams& p, double sigma_t, double h) {
  switch (p.law) {
    case CuttingLaw::Goktan:
      return goktanPickForce(sigma_t, h, p.alpha_a, p.psi);
    case CuttingLaw::Evans:
      return evansPeakPickForce(sigma_t, p.sigma_c.at(sigma_t), h, p.theta_tip);
    case CuttingLaw::Power:
      return powerPickForce(sigma_t, h, goktanAngleFactor(p.alpha_a, p.psi), p.h_r, p.a);
  }
  return 0.0;
}

}  // namespace shearer
