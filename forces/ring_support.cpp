#include "forces/ring_support.h"

#include "forces/param_checks.h"

namespace shearer {
namespace {

/// Owner named in every parameter message of this element.
const char* const kOwner = "ring support";

}  // namespace

void RingSupportLaw::validate() const {
  checks::requirePositive(kOwner, "stiffness k", "N m/rad", k);
  checks::requireNonNegative(kOwner, "damping c", "N m s/rad", c);
}

const RingSupport& RingSupport::add(SimTK::GeneralForceSubsystem& forces,
                                    const SimTK::MobilizedBody& body, double k, double c) {
  auto* impl = new RingSupport(body, k, c);
  SimTK::Force::Custom(forces, impl);
  return *impl;
}

RingSupport::RingSupport(const SimTK::MobilizedBody& body, double k, double c)
    : body_(body), law_{k, c} {
  law_.validate();
}

double RingSupport::calcTorque(const SimTK::State& s) const {
  return law_.torque(body_.getQ(s), body_.getU(s));
}

double RingSupport::calcDissipatedPower(const SimTK::State& s) const {
  return law_.dissipatedPower(body_.getU(s));
}

void RingSupport::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                            SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
  body_.applyMobilityForce(s, calcTorque(s), mobilityForces);
}

SimTK::Real RingSupport::calcPotentialEnergy(const SimTK::State& s) const {
  return law_.energy(body_.getQ(s));
}

void RingSupport::realizeModel(SimTK::State& s) const {
  body_.realizeModel(s);
}

}  // namespace shearer
