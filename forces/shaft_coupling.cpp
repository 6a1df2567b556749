#include "forces/shaft_coupling.h"

#include "forces/param_checks.h"

namespace shearer {

namespace {

/// Owner named in every parameter message of this element.
const char* const kOwner = "shaft coupling";

}  // namespace

void ShaftCouplingLaw::validate() const {
  checks::requirePositive(kOwner, "stiffness k", "N m/rad", k);
  checks::requireNonNegative(kOwner, "damping c", "N m s/rad", c);
  checks::requirePositive(kOwner, "speed ratio", "", ratio);
}

const ShaftCoupling& ShaftCoupling::add(SimTK::GeneralForceSubsystem& forces,
                                        const SimTK::MobilizedBody& from,
                                        const SimTK::MobilizedBody& to,
                                        const ShaftCouplingLaw& law) {
  auto* impl = new ShaftCoupling(from, to, law);
  SimTK::Force::Custom(forces, impl);
  return *impl;
}

ShaftCoupling::ShaftCoupling(const SimTK::MobilizedBody& from, const SimTK::MobilizedBody& to,
                             const ShaftCouplingLaw& law)
    : from_(from), to_(to), law_(law) {
  law_.validate();
}

double ShaftCoupling::calcTwist(const SimTK::State& s) const {
  return law_.twist(from_.getQ(s), to_.getQ(s));
}

double ShaftCoupling::calcTwistRate(const SimTK::State& s) const {
  return law_.twistRate(from_.getU(s), to_.getU(s));
}

double ShaftCoupling::calcTorque(const SimTK::State& s) const {
  return law_.torque(calcTwist(s), calcTwistRate(s));
}

double ShaftCoupling::calcDissipatedPower(const SimTK::State& s) const {
  return law_.dissipatedPower(calcTwistRate(s));
}

void ShaftCoupling::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                              SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
  const double T = calcTorque(s);
  from_.applyMobilityForce(s, law_.torqueOnFrom(T), mobilityForces);
  to_.applyMobilityForce(s, law_.torqueOnTo(T), mobilityForces);
}

SimTK::Real ShaftCoupling::calcPotentialEnergy(const SimTK::State& s) const {
  return law_.energy(calcTwist(s));
}

void ShaftCoupling::realizeModel(SimTK::State& s) const {
  from_.realizeModel(s);
  to_.realizeModel(s);
}

}  // namespace shearer
