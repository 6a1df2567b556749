// Torsional support of the ring gear to the housing (docs/theory.md section 2).
#pragma once

#include <Simbody.h>

#include "forces/pin_coordinate.h"

namespace shearer {

/// Law of the ring support: the ring, or any body, held to the housing by a torsional
/// spring-damper.
///   theta     angle of the body from its rest position, rad
///   T         -(k theta + c dtheta/dt), torque on the body, N m
/// Stored energy 0.5 k theta^2 (J), dissipated power c (dtheta/dt)^2 (W).
struct RingSupportLaw {
  double k = 0;  ///< torsional stiffness, N m/rad, > 0
  double c = 0;  ///< torsional damping, N m s/rad, >= 0

  /// Throws std::invalid_argument naming the parameter when out of range.
  void validate() const;
  /// Support torque on the body at angle theta (rad) and speed w (rad/s), N m.
  double torque(double theta, double w) const { return -(k * theta + c * w); }
  /// Stored energy at angle theta (rad), J.
  double energy(double theta) const { return 0.5 * k * theta * theta; }
  /// Power dissipated at speed w (rad/s), W (>= 0).
  double dissipatedPower(double w) const { return c * w * w; }
};

/// Simbody adapter of RingSupportLaw on a single-dof (Pin) body measured from the housing.
class RingSupport : public SimTK::Force::Custom::Implementation {
 public:
  /// Adds the support of `body` (stiffness k, N m/rad, > 0; damping c, N m s/rad, >= 0) to
  /// `forces`; returns the implementation (owned by the force).
  static const RingSupport& add(SimTK::GeneralForceSubsystem& forces,
                                const SimTK::MobilizedBody& body, double k, double c);
  /// k: stiffness N m/rad (> 0); c: damping N m s/rad (>= 0).
  RingSupport(const SimTK::MobilizedBody& body, double k, double c);

  /// Support torque on the body, N m (Velocity stage).
  double calcTorque(const SimTK::State& s) const;
  /// Power dissipated, W (>= 0).
  double calcDissipatedPower(const SimTK::State& s) const;
  /// The law the support applies.
  const RingSupportLaw& getLaw() const { return law_; }

  /// Applies the support torque to the body's mobility, N m.
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces,
                 SimTK::Vector& mobilityForces) const override;
  /// Stored energy 0.5 k theta^2, J.
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override;
  /// Finds the places of its body's q and u in the State (PinCoordinate).
  void realizeModel(SimTK::State& s) const override;

 private:
  mutable PinCoordinate body_;  ///< the body's q and u
  RingSupportLaw law_;
};

}  // namespace shearer
