// Torsional shaft coupling with a speed ratio between two Pin bodies (docs/theory.md section 2).
#pragma once

#include <Simbody.h>

#include "forces/pin_coordinate.h"
#include "forces/shaft_coupling_law.h"

namespace shearer {

/// Simbody adapter: a Force::Custom between two single-dof (Pin) mobilized bodies.
class ShaftCoupling : public SimTK::Force::Custom::Implementation {
 public:
  /// Adds the coupling to `forces`; returns the implementation (owned by the force).
  static const ShaftCoupling& add(SimTK::GeneralForceSubsystem& forces,
                                  const SimTK::MobilizedBody& from, const SimTK::MobilizedBody& to,
                                  const ShaftCouplingLaw& law);

  /// The coupling between `from` and `to`; throws std::invalid_argument naming a parameter
  /// out of range.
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
  /// The coupling law.
  const ShaftCouplingLaw& getLaw() const { return law_; }

  /// Applies -T to "from" and ratio * T to "to", N m.
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces,
                 SimTK::Vector& mobilityForces) const override;
  /// Stored energy 0.5 k e^2, J.
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override;
  /// Finds the places of its bodies' q and u in the State (PinCoordinate).
  void realizeModel(SimTK::State& s) const override;

 private:
  mutable PinCoordinate from_, to_;  ///< the bodies' q and u
  ShaftCouplingLaw law_;
};

}  // namespace shearer
