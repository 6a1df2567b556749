// Torsional support of the ring gear to the housing (docs/theory.md section 2).
#pragma once

#include <Simbody.h>

namespace shearer {

/// Ring support (docs/theory.md section 2): the ring, or any body, held to the housing by a
/// torsional spring-damper: torque -(k theta + c dtheta/dt).
class RingSupport : public SimTK::Force::Custom::Implementation {
 public:
  static const RingSupport& add(SimTK::GeneralForceSubsystem& forces,
                                const SimTK::MobilizedBody& body, double k, double c);
  /// k: stiffness N m/rad (> 0); c: damping N m s/rad (>= 0).
  RingSupport(const SimTK::MobilizedBody& body, double k, double c);

  /// Support torque on the body, N m.
  double calcTorque(const SimTK::State& s) const;
  /// Power dissipated, W.
  double calcDissipatedPower(const SimTK::State& s) const;

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces,
                 SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override;

 private:
  SimTK::MobilizedBody body_;
  double k_, c_;
};

}  // namespace shearer
