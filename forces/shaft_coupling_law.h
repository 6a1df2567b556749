// The law of a torsional shaft coupling with a speed ratio (docs/theory.md section 2). No
// Simbody here: the adapter is forces/shaft_coupling.h.
#pragma once

namespace shearer {

/// Law of a torsional coupling with ratio:
///   e = theta_from - ratio * theta_to            (rad, referred to the "from" side)
///   T = k e + c de/dt                             (N m)
///   torque on "from": -T,  torque on "to": +ratio * T
/// Stored energy 0.5 k e^2 (J), dissipated power c (de/dt)^2 (W).
struct ShaftCouplingLaw {
  double k = 0;      ///< torsional stiffness, N m/rad, > 0
  double c = 0;      ///< torsional damping, N m s/rad, >= 0
  double ratio = 1;  ///< speed ratio from/to, -, > 0

  /// Throws std::invalid_argument naming the parameter when out of range.
  void validate() const;
  /// Twist e of the "from" angle against the "to" angle (rad each), rad.
  double twist(double theta_from, double theta_to) const { return theta_from - ratio * theta_to; }
  /// Twist rate de/dt from the two speeds (rad/s each), rad/s.
  double twistRate(double w_from, double w_to) const { return w_from - ratio * w_to; }
  /// Transmitted torque T for twist e (rad) and its rate (rad/s), N m.
  double torque(double e, double e_dot) const { return k * e + c * e_dot; }
  /// Torque the coupling applies to the "from" body for transmitted torque T (N m), N m.
  double torqueOnFrom(double T) const { return -T; }
  /// Torque the coupling applies to the "to" body for transmitted torque T (N m), N m.
  double torqueOnTo(double T) const { return ratio * T; }
  /// Stored energy 0.5 k e^2 for twist e (rad), J.
  double energy(double e) const { return 0.5 * k * e * e; }
  /// Power dissipated by the damper c (de/dt)^2 for twist rate e_dot (rad/s), W (>= 0).
  double dissipatedPower(double e_dot) const { return c * e_dot * e_dot; }
};

}  // namespace shearer
