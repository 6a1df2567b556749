// Torsional shaft coupling with a speed ratio between two Pin bodies (docs/theory.md section 2).
#pragma once

#include <Simbody.h>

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
  double torque(double e, double e_dot) const { return k * e + c * e_dot; }
};

/// Simbody adapter: a Force::Custom between two single-dof (Pin) mobilized bodies.
class ShaftCoupling : public SimTK::Force::Custom::Implementation {
 public:
  /// Adds the coupling to `forces`; returns the implementation (owned by the force).
  static const ShaftCoupling& add(SimTK::GeneralForceSubsystem& forces,
                                  const SimTK::MobilizedBody& from, const SimTK::MobilizedBody& to,
                                  const ShaftCouplingLaw& law);

  ShaftCoupling(const SimTK::MobilizedBody& from, const SimTK::MobilizedBody& to,
                const ShaftCouplingLaw& law);

  /// Angle error e, rad (Position stage).
  double calcTwist(const SimTK::State& s) const;
  /// Twist rate de/dt, rad/s (Velocity stage).
  double calcTwistRate(const SimTK::State& s) const;
  /// Transmitted torque T, N m (Velocity stage).
  double calcTorque(const SimTK::State& s) const;
  /// Power dissipated by the damper, W, >= 0.
  double calcDissipatedPower(const SimTK::State& s) const;
  const ShaftCouplingLaw& getLaw() const { return law_; }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces,
                 SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override;

 private:
  SimTK::MobilizedBody from_, to_;
  ShaftCouplingLaw law_;
};

}  // namespace shearer
