#include "model/gear_geometry.h"

#include <cmath>

#include "forces/constants.h"
#include "model/tvms.h"

namespace shearer {

double pitchRadius(double module, int z) {
  return 0.5 * module * z;
}

double baseRadius(double module, int z, double alpha) {
  return pitchRadius(module, z) * std::cos(alpha);
}

double contactRatioExternal(double module, int z1, int z2, double alpha, double addendum) {
  const double r1 = pitchRadius(module, z1), r2 = pitchRadius(module, z2);
  const double rb1 = r1 * std::cos(alpha), rb2 = r2 * std::cos(alpha);
  const double ra1 = r1 + addendum * module, ra2 = r2 + addendum * module;
  const double a = r1 + r2;
  const double path =
      std::sqrt(ra1 * ra1 - rb1 * rb1) + std::sqrt(ra2 * ra2 - rb2 * rb2) - a * std::sin(alpha);
  return path / (kPi * module * std::cos(alpha));
}

double contactRatioInternal(double module, int z_p, int z_r, double alpha, double addendum) {
  const double rp = pitchRadius(module, z_p), rr = pitchRadius(module, z_r);
  const double rbp = rp * std::cos(alpha), rbr = rr * std::cos(alpha);
  const double rap = rp + addendum * module;
  const double rar = ringTipRadius(module, z_r, addendum);
  if (ringTipInsideBase(module, z_r, alpha, addendum)) return std::nan("");
  const double a = rr - rp;
  const double path =
      std::sqrt(rap * rap - rbp * rbp) - std::sqrt(rar * rar - rbr * rbr) + a * std::sin(alpha);
  return path / (kPi * module * std::cos(alpha));
}

double ringTipRadius(double module, int z_r, double addendum) {
  return pitchRadius(module, z_r) - addendum * module;
}

bool ringTipInsideBase(double module, int z_r, double alpha, double addendum) {
  return ringTipRadius(module, z_r, addendum) < baseRadius(module, z_r, alpha);
}

double frac(double x) {
  const double f = x - std::floor(x);
  return f >= 1.0 ? 0.0 : f;
}

double rootRadius(double module, int z, double dedendum, bool internal) {
  tvms::ToothGeometry g{z, module, 0.0, 1.0, internal, {}};
  g.blank.dedendum = dedendum;
  return tvms::toothRadii(g).r_f;
}

namespace {

// A gear of the model's layout; the body ratio of the fillet-foundation term from its bore
// (external) or rim (ring) radius.
tvms::ToothGeometry gear(int z, double module, double alpha, double addendum,
                         const ToothBodyParams& teeth, bool internal, double body_radius) {
  tvms::ToothGeometry g{z, module, alpha, addendum, internal, {}};
  g.blank.dedendum = teeth.dedendum;
  const double r_f = rootRadius(module, z, teeth.dedendum, internal);
  g.blank.body_ratio = internal ? body_radius / r_f : r_f / body_radius;
  return g;
}

tvms::GearPair pairOf(const tvms::ToothGeometry& g1, const tvms::ToothGeometry& g2,
                      double face_width, const ToothBodyParams& teeth) {
  tvms::GearPair pair;
  pair.g1 = g1;
  pair.g2 = g2;
  pair.face_width = face_width;
  pair.material.E = teeth.E;
  pair.material.nu = teeth.nu;
  return pair;
}

}  // namespace

tvms::GearPair sunPlanetPair(const PlanetaryParams& p) {
  return pairOf(gear(p.z_s, p.module, p.alpha, p.addendum, p.teeth, false, p.r_bore_sun),
                gear(p.z_p, p.module, p.alpha, p.addendum, p.teeth, false, p.r_bore_planet),
                p.face_width, p.teeth);
}

tvms::GearPair ringPlanetPair(const PlanetaryParams& p) {
  return pairOf(gear(p.z_p, p.module, p.alpha, p.addendum, p.teeth, false, p.r_bore_planet),
                gear(p.z_r, p.module, p.alpha, p.addendum, p.teeth, true, p.r_rim_ring),
                p.face_width, p.teeth);
}

tvms::GearPair stagePair(const SpurStageParams& s) {
  return pairOf(gear(s.z_1, s.module, s.alpha, s.addendum, s.teeth, false, s.r_bore_1),
                gear(s.z_2, s.module, s.alpha, s.addendum, s.teeth, false, s.r_bore_2),
                s.face_width, s.teeth);
}

PlanetaryGeometry planetaryGeometry(const PlanetaryParams& p) {
  PlanetaryGeometry g;
  g.r_s = pitchRadius(p.module, p.z_s);
  g.r_p = pitchRadius(p.module, p.z_p);
  g.r_r = pitchRadius(p.module, p.z_r);
  g.r_bs = g.r_s * std::cos(p.alpha);
  g.r_bp = g.r_p * std::cos(p.alpha);
  g.r_br = g.r_r * std::cos(p.alpha);
  g.r_c = g.r_s + g.r_p;
  g.eps_sp = contactRatioExternal(p.module, p.z_s, p.z_p, p.alpha, p.addendum);
  g.eps_rp = contactRatioInternal(p.module, p.z_p, p.z_r, p.alpha, p.addendum);
  // The phases the tooth positions give (tests/model/test_planet_phasing.cpp derives them).
  for (double phi : p.planet_angles) {
    g.gamma_s.push_back(tvms::sunMeshPhase(p.z_s, phi));
    g.gamma_r.push_back(frac(tvms::ringMeshPhase(p.z_r, phi) + p.gamma_rs));
  }
  g.ratio = 1.0 + static_cast<double>(p.z_r) / p.z_s;
  return g;
}

double meanMeshStiffness(const MeshParams& m, double eps) {
  if (eps >= 2.0) return m.k_double;
  const double duty = eps - 1.0;
  return duty * m.k_double + (1.0 - duty) * m.k_single;
}

double meshDamping(const MeshParams& m, double eps, double J1, double r_b1, double J2,
                   double r_b2) {
  return meshDamping(m.zeta, meanMeshStiffness(m, eps), J1, r_b1, J2, r_b2);
}

double meshDamping(double zeta, double k_mean, double J1, double r_b1, double J2, double r_b2) {
  const double m_e = J1 * J2 / (J1 * r_b2 * r_b2 + J2 * r_b1 * r_b1);
  return 2.0 * zeta * std::sqrt(k_mean * m_e);
}

double totalRatio(const Model& model) {
  double r = model.input_shaft.ratio *
             (1.0 + static_cast<double>(model.planetary.z_r) / model.planetary.z_s);
  // Each external spur pair reverses the direction of rotation.
  for (const auto& s : model.stages) r *= -static_cast<double>(s.z_2) / s.z_1;
  return r;
}

}  // namespace shearer
