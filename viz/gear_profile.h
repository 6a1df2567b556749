// Involute spur-gear tooth profiles for display, and the tooth phasing that makes drawn
// gears mesh. Plain geometry over tooth numbers and module; no Simbody, no GL.
#pragma once

#include <vector>

namespace shearer::viz {

/// A point in the plane of a gear, m.
struct Point2 {
  double x = 0, y = 0;
};

/// Standard basic rack form of one gear, as drawn.
struct ToothForm {
  int z = 0;               ///< number of teeth, >= 3
  double module = 0;       ///< m, > 0
  double alpha = 0;        ///< pressure angle, rad, in (0, pi/4]
  double addendum = 1.0;   ///< addendum coefficient h_a*, -: tip radius r + h_a* m (external)
  double dedendum = 1.25;  ///< dedendum coefficient h_f*, -: root radius r - h_f* m (external)
  double backlash = 0.04;  ///< display backlash, circumferential at the pitch circle, in
                           ///< modules, -: each drawn tooth is this much thinner (>= 0)
  bool internal = false;   ///< internal teeth (a ring gear): tips point to the centre
};

/// One tooth centred on the +x axis, as levels from its base (on the root circle) to its tip:
/// the flanks pass through (radius[i], +-half_angle[i]) in polar coordinates.
struct ToothLevels {
  std::vector<double> radius;      ///< m, base first, tip last
  std::vector<double> half_angle;  ///< rad, > 0
};

/// Pitch radius m z / 2, m.
double pitchRadiusOf(const ToothForm& f);
/// Tip radius (external: outside the pitch circle; internal: inside it), m.
double tipRadius(const ToothForm& f);
/// Root radius (external: inside the pitch circle; internal: outside it), m.
double rootRadius(const ToothForm& f);

/// Involute function inv(a) = tan(a) - a.
double involute(double a);

/// The drawn tooth: the involute above the base circle, a radial line below it down to the
/// root circle (no fillet, no undercut). `flank_levels` points on the involute part (>= 2).
/// Throws std::invalid_argument on a bad form (teeth, module, angle).
ToothLevels toothLevels(const ToothForm& f, int flank_levels = 6);

/// The closed outline of the whole gear with tooth k centred at angle 2 pi k / z, in order of
/// increasing angle around the gear: flank, tip arc, flank, root arc, next tooth. The same
/// points as `toothLevels` (the tip and root arcs get `arc_points` interior points each).
std::vector<Point2> gearOutline(const ToothForm& f, int flank_levels = 6, int arc_points = 2);

/// Half the angular width of the material of the drawn gear at radius rho (m) around a tooth
/// centre, rad; 0 where the radius is outside the tooth (tip side) and pi / z on the root side
/// (solid ring or solid hub). For tests and for placing markers.
double toothHalfAngleAt(const ToothForm& f, double rho);

// Tooth phases. A gear's phase theta0 is the angle of its tooth 0 centre in its body frame;
// two gears mesh when at their common pitch point a tooth of one faces a space of the other.

/// Phase of gear 2 in an external pair: gear 1 at c_1 with phase theta1, gear 2 at c_2;
/// `beta` is the direction of c_2 seen from c_1, rad. Returns theta2 in [0, 2 pi / z_2).
double externalMatePhase(int z_1, double theta1, int z_2, double beta);
/// Phase of the ring (internal z_r) meshing a pinion z_p of phase theta_p whose centre lies in
/// direction `phi` from the ring centre, rad. Returns theta_r in [0, 2 pi / z_r).
double internalMatePhase(int z_p, double theta_p, int z_r, double phi);
/// How far, in teeth, the drawn pair is from a proper mesh: 0 when a tooth faces a space at
/// the pitch point, 0.5 when teeth face teeth. For checks. External pair (gear 2 in direction
/// beta from gear 1).
double externalMeshMismatch(int z_1, double theta1, int z_2, double theta2, double beta);
/// The same for a pinion inside a ring, pinion centre in direction phi from the ring centre.
double internalMeshMismatch(int z_p, double theta_p, int z_r, double theta_r, double phi);

}  // namespace shearer::viz
