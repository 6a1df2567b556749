#include "forces/ring_support.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace shearer {

const RingSupport& RingSupport::add(SimTK::GeneralForceSubsystem& forces,
                                    const SimTK::MobilizedBody& body, double k, double c) {
  auto* impl = new RingSupport(body, k, c);
  SimTK::Force::Custom(forces, impl);
  return *impl;
}

RingSupport::RingSupport(const SimTK::MobilizedBody& body, double k, double c)
    : body_(body), k_(k), c_(c) {
  if (!(k > 0) || !std::isfinite(k))
    throw std::invalid_argument("ring support: stiffness must be > 0 N m/rad, got " +
                                std::to_string(k));
  if (!(c >= 0) || !std::isfinite(c))
    throw std::invalid_argument("ring support: damping must be >= 0 N m s/rad, got " +
                                std::to_string(c));
}

double RingSupport::calcTorque(const SimTK::State& s) const {
  return -(k_ * body_.getOneQ(s, 0) + c_ * body_.getOneU(s, 0));
}

double RingSupport::calcDissipatedPower(const SimTK::State& s) const {
  const double w = body_.getOneU(s, 0);
  return c_ * w * w;
}

void RingSupport::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                            SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
  body_.applyOneMobilityForce(s, 0, calcTorque(s), mobilityForces);
}

SimTK::Real RingSupport::calcPotentialEnergy(const SimTK::State& s) const {
  const double q = body_.getOneQ(s, 0);
  return 0.5 * k_ * q * q;
}

}  // namespace shearer
