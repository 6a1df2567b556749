#include "forces/shaft_coupling.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace shearer {

void ShaftCouplingLaw::validate() const {
  if (!(k > 0) || !std::isfinite(k))
    throw std::invalid_argument("shaft coupling: stiffness k must be > 0 N m/rad, got " +
                                std::to_string(k));
  if (!(c >= 0) || !std::isfinite(c))
    throw std::invalid_argument("shaft coupling: damping c must be >= 0 N m s/rad, got " +
                                std::to_string(c));
  if (!(ratio > 0) || !std::isfinite(ratio))
    throw std::invalid_argument("shaft coupling: ratio must be > 0, got " + std::to_string(ratio));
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
  return from_.getOneQ(s, 0) - law_.ratio * to_.getOneQ(s, 0);
}

double ShaftCoupling::calcTwistRate(const SimTK::State& s) const {
  return from_.getOneU(s, 0) - law_.ratio * to_.getOneU(s, 0);
}

double ShaftCoupling::calcTorque(const SimTK::State& s) const {
  return law_.torque(calcTwist(s), calcTwistRate(s));
}

double ShaftCoupling::calcDissipatedPower(const SimTK::State& s) const {
  const double r = calcTwistRate(s);
  return law_.c * r * r;
}

void ShaftCoupling::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                              SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
  const double T = calcTorque(s);
  from_.applyOneMobilityForce(s, 0, -T, mobilityForces);
  to_.applyOneMobilityForce(s, 0, law_.ratio * T, mobilityForces);
}

SimTK::Real ShaftCoupling::calcPotentialEnergy(const SimTK::State& s) const {
  const double e = calcTwist(s);
  return 0.5 * law_.k * e * e;
}

}  // namespace shearer
