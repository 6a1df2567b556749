#include "system/operator_rhs.h"

#include <algorithm>

namespace shearer {

OperatorRhs::OperatorRhs(const SimTK::MultibodySystem& system, RhsParts parts)
    : system_(system), matter_(system.getMatterSubsystem()), parts_(std::move(parts)) {}

void OperatorRhs::calc(const SimTK::State& s, double* ydot) const {
  system_.realize(s, SimTK::Stage::Velocity);
  const int nb = matter_.getNumBodies(), nu = s.getNU(), nq = s.getNQ(), nz = s.getNZ();
  if (body_.size() != nb) {
    body_.resize(nb);
    particle_.resize(matter_.getNumParticles());
    mobility_.resize(nu);
    udot_.resize(nu);
  }
  body_.setToZero();
  particle_.setToZero();
  mobility_.setToZero();
  for (const SimTK::Force::Custom::Implementation* f : parts_.custom)
    f->calcForce(s, body_, particle_, mobility_);
  for (const SimTK::Force& f : parts_.others) {
    if (f.isDisabled(s)) continue;
    f.calcForceContribution(s, body_other_, particle_other_, mobility_other_);
    body_ += body_other_;
    mobility_ += mobility_other_;
  }
  // residual = M udot + f_inertial - f_applied at udot = 0, so M udot = -residual.
  matter_.calcResidualForceIgnoringConstraints(s, mobility_, body_, no_udot_, residual_);
  residual_ *= -1.0;
  matter_.multiplyByMInv(s, residual_, udot_);

  // N u, computed at Stage::Velocity.
  const double* qdot = s.getQDot().getContiguousScalarData();
  std::copy(qdot, qdot + nq, ydot);
  const double* udot = udot_.getContiguousScalarData();
  std::copy(udot, udot + nu, ydot + nq);
  double* zdot = ydot + nq + nu;
  std::fill(zdot, zdot + nz, 0.0);
  for (const ZDerivatives* z : parts_.z_sources) z->calcZDot(s, zdot);
}

}  // namespace shearer
