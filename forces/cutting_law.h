// The force of one pick as a function of its cutting depth (docs/theory.md section 4): the
// Goktan law of the paper (the default, a mean force), Evans's peak-force law of conical
// picks, and a power law in the depth. Plain functions over a parameter struct, no Simbody.
#pragma once

namespace shearer {

/// Which force law a pick follows.
enum class CuttingLaw {
  Goktan,  ///< Z = 4 pi sigma_t h^2 sin^2(x) / cos(x)
  /// Evans's peak cutting force F' = 16 pi sigma_t^2 h^2 / (sigma_c cos^2(theta / 2)): the
  /// force at which the coal breaks out, not a mean over the chip's cycle, so a drum load
  /// from it is the load of every pick at its peak (at the default drum 1.99 times the
  /// Goktan mean; docs/theory.md section 4, "Pick force").
  Evans,
  Power,  ///< F = G sigma_t h_r^2 (h / h_r)^a, G = 4 pi sin^2(x) / cos(x)
};

/// Compressive strength of the coal as a function of its tensile strength, for the Evans law:
/// the ratio sigma_c / sigma_t is interpolated linearly in sigma_t between two seams and held
/// beyond them, so each seam keeps its own compressive strength and a pick's varied tensile
/// strength carries its compressive strength with it. Equal tensile strengths: the first seam's
/// ratio.
struct CompressiveStrength {
  double sigma_t1 = 0;  ///< tensile strength of seam 1, Pa, > 0
  double sigma_c1 = 0;  ///< compressive strength of seam 1, Pa, > 0
  double sigma_t2 = 0;  ///< tensile strength of seam 2, Pa, > 0
  double sigma_c2 = 0;  ///< compressive strength of seam 2, Pa, > 0
  /// sigma_c at tensile strength sigma_t (Pa, >= 0), Pa.
  double at(double sigma_t) const;
};

/// Parameters of the pick force laws; each law reads only its own.
struct CuttingLawParams {
  CuttingLaw law = CuttingLaw::Goktan;
  double alpha_a = 0;           ///< attack angle, rad, in (0, pi/2) (Goktan, power)
  double psi = 0;               ///< pick-coal friction angle, rad, in [0, pi/2) (Goktan, power)
  double theta_tip = 0;         ///< cone tip angle theta, rad, in (0, pi) (Evans)
  CompressiveStrength sigma_c;  ///< compressive strength (Evans)
  double a = 0;                 ///< exponent of the power law, -, in (0, 4] (power)
  double h_r = 0;               ///< reference depth of the power law, m, > 0 (power)

  /// Throws std::invalid_argument naming the parameter of the chosen law when out of range
  /// (the Goktan angles are checked by GoktanParams::validate()).
  void validate() const;
};

/// Angle term x = 0.5 (pi/2 - alpha_a) + psi, rad.
double goktanAngle(double alpha_a, double psi);
/// Goktan's angle factor G = 4 pi sin^2(x) / cos(x), -.
double goktanAngleFactor(double alpha_a, double psi);
/// Mean cutting force of one pick Z = 4 pi sigma_t h^2 sin^2(x) / cos(x), N.
/// sigma_t: Pa; h: cutting depth, m.
double goktanPickForce(double sigma_t, double h, double alpha_a, double psi);
/// Evans's peak cutting force of a conical (point-attack) pick,
/// F' = 16 pi sigma_t^2 h^2 / (sigma_c cos^2(theta/2)), N (Evans, "A theory of the cutting
/// force for point-attack picks", Int. J. Min. Eng. 2 (1984) 63-71): the force at which the
/// coal around the tip breaks out, the peak of the force over a chip's cycle.
/// sigma_t, sigma_c: Pa (0 for sigma_c <= 0); h: cutting depth, m; theta: cone tip angle, rad.
double evansPeakPickForce(double sigma_t, double sigma_c, double h, double theta);
/// The power law F = G sigma_t h_r^2 (h / h_r)^a, N (0 for h <= 0); G: goktanAngleFactor,
/// sigma_t: Pa, h and h_r: m, a: -.
double powerPickForce(double sigma_t, double h, double G, double h_r, double a);
/// The force of one pick at cutting depth h (m) in coal of tensile strength sigma_t (Pa) by
/// the chosen law, N (>= 0): a mean force for Goktan and the power law, the peak force for
/// Evans.
double pickForce(const CuttingLawParams& p, double sigma_t, double h);

}  // namespace shearer
