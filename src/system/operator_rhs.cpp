#include "system/operator_rhs.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace shearer {
namespace {

/// Two mass matrices, at the given state and with every angle moved, must agree to this
/// fraction of the largest entry for the constant-mass form (they agree exactly but for
/// round-off when the kinetic energy does not depend on q).
constexpr double kConstantMassRel = 1e-12;
/// The angle each coordinate is moved by for that check, rad (no special angle).
constexpr double kProbeAngle = 0.7312;

Eigen::MatrixXd massMatrix(const SimTK::MultibodySystem& system, SimTK::State& s) {
  system.realize(s, SimTK::Stage::Position);
  SimTK::Matrix M;
  system.getMatterSubsystem().calcM(s, M);
  Eigen::MatrixXd E(M.nrow(), M.ncol());
  for (int i = 0; i < M.nrow(); ++i)
    for (int j = 0; j < M.ncol(); ++j) E(i, j) = M(i, j);
  return E;
}

}  // namespace

OperatorRhs::OperatorRhs(const SimTK::MultibodySystem& system, RhsParts parts,
                         const SimTK::State& s0)
    : system_(system), matter_(system.getMatterSubsystem()), parts_(std::move(parts)) {
  SimTK::State s = s0;
  const int nq = s.getNQ(), nu = s.getNU();
  if (!parts_.mobility_forces_only || nq != nu) return;
  // Pins: qdot = N u with N the identity.
  system_.realize(s, SimTK::Stage::Position);
  SimTK::Vector u(nu), qdot(nq);
  for (int i = 0; i < nu; ++i) u[i] = 1.0 + i;
  matter_.multiplyByN(s, false, u, qdot);
  for (int i = 0; i < nq; ++i)
    if (qdot[i] != u[i]) return;
  const Eigen::MatrixXd M0 = massMatrix(system_, s);
  for (int i = 0; i < nq; ++i) s.updQ()[i] += kProbeAngle * (1 + i);
  const Eigen::MatrixXd M1 = massMatrix(system_, s);
  if ((M1 - M0).cwiseAbs().maxCoeff() > kConstantMassRel * M0.cwiseAbs().maxCoeff()) return;
  const Eigen::MatrixXd inv = M0.inverse();
  m_inv_.assign(inv.data(), inv.data() + nu * nu);  // column-major = row-major of the
                                                    // transpose; M^-1 is symmetric
}

void OperatorRhs::calc(const SimTK::State& s, double* ydot) const {
  const int nu = s.getNU(), nq = s.getNQ(), nz = s.getNZ();
  if (hasConstantMass()) {
    system_.realize(s, SimTK::Stage::Time);
    if (mobility_.size() != nu) {
      mobility_.resize(nu);
      body_.resize(matter_.getNumBodies());
      particle_.resize(matter_.getNumParticles());
    }
    mobility_.setToZero();
    for (const SimTK::Force::Custom::Implementation* f : parts_.custom)
      f->calcForce(s, body_, particle_, mobility_);
    for (const SimTK::Force& f : parts_.others) {
      if (f.isDisabled(s)) continue;
      f.calcForceContribution(s, body_other_, particle_other_, mobility_other_);
      mobility_ += mobility_other_;
    }
    const double* u = s.getU().getContiguousScalarData();
    std::copy(u, u + nq, ydot);
    const double* f = mobility_.getContiguousScalarData();
    double* udot = ydot + nq;
    for (int i = 0; i < nu; ++i) {
      const double* row = &m_inv_[static_cast<std::size_t>(i) * nu];
      double a = 0;
      for (int j = 0; j < nu; ++j) a += row[j] * f[j];
      udot[i] = a;
    }
    double* zdot = ydot + nq + nu;
    std::fill(zdot, zdot + nz, 0.0);
    for (const ZDerivatives* z : parts_.z_sources) z->calcZDot(s, zdot);
    return;
  }
  system_.realize(s, SimTK::Stage::Velocity);
  const int nb = matter_.getNumBodies();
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
