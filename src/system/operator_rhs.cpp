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

/// Work arrays of one force sum.
struct ForceArrays {
  SimTK::Vector_<SimTK::SpatialVec>& body;
  SimTK::Vector_<SimTK::Vec3>& particle;
  SimTK::Vector& mobility;
};

/// Sets every entry of a contiguous vector to zero in place (Vector::setToZero goes through
/// the virtual element helper, a call per element).
template <class E>
void zero(SimTK::Vector_<E>& v) {
  constexpr int kScalars = SimTK::CNT<E>::NActualScalars;
  if (v.size() > 0) std::fill_n(v.updContiguousScalarData(), v.size() * kScalars, 0.0);
}

/// Sums every force element of `parts` into `sum`; `tmp` holds one handle's contribution.
void sumForces(const RhsParts& parts, const SimTK::State& s, const ForceArrays& sum,
               const ForceArrays& tmp) {
  zero(sum.body);
  zero(sum.particle);
  zero(sum.mobility);
  for (const SimTK::Force::Custom::Implementation* f : parts.custom)
    f->calcForce(s, sum.body, sum.particle, sum.mobility);
  for (const SimTK::Force& f : parts.others) {
    if (f.isDisabled(s)) continue;
    f.calcForceContribution(s, tmp.body, tmp.particle, tmp.mobility);
    sum.body += tmp.body;
    sum.mobility += tmp.mobility;
  }
}

}  // namespace

OperatorRhs::OperatorRhs(const SimTK::MultibodySystem& system, RhsParts parts,
                         const SimTK::State& s0)
    : system_(system), matter_(system.getMatterSubsystem()), parts_(std::move(parts)) {
  SimTK::State s = s0;
  const int nq = s.getNQ(), nu = s.getNU();
  body_.resize(matter_.getNumBodies());
  particle_.resize(matter_.getNumParticles());
  mobility_.resize(nu);
  udot_.resize(nu);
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
  double* udot = ydot + nq;
  const ForceArrays sum{body_, particle_, mobility_};
  const ForceArrays tmp{body_other_, particle_other_, mobility_other_};
  if (hasConstantMass()) {
    // Nothing is realized: the custom elements read time, q, u, z and discrete state straight
    // from the State, and the handle elements of a train (RhsParts::others, mobility constant
    // forces) a discrete variable. Realizing Time would cost every body and element of the
    // system a call, four times a step, and the next setTime() and updY() would pop it again.
    sumForces(parts_, s, sum, tmp);
    const double* u = s.getU().getContiguousScalarData();
    std::copy(u, u + nq, ydot);  // qdot = u for Pins
    const double* f = mobility_.getContiguousScalarData();
    for (int i = 0; i < nu; ++i) {
      const double* row = &m_inv_[static_cast<std::size_t>(i) * nu];
      double a = 0;
      for (int j = 0; j < nu; ++j) a += row[j] * f[j];
      udot[i] = a;
    }
  } else {
    system_.realize(s, SimTK::Stage::Velocity);
    sumForces(parts_, s, sum, tmp);
    // residual = M udot + f_inertial - f_applied at udot = 0, so M udot = -residual.
    matter_.calcResidualForceIgnoringConstraints(s, mobility_, body_, no_udot_, residual_);
    residual_ *= -1.0;
    matter_.multiplyByMInv(s, residual_, udot_);
    const double* qdot = s.getQDot().getContiguousScalarData();  // N u, at Stage::Velocity
    std::copy(qdot, qdot + nq, ydot);
    const double* ud = udot_.getContiguousScalarData();
    std::copy(ud, ud + nu, udot);
  }
  double* zdot = ydot + nq + nu;
  std::fill(zdot, zdot + nz, 0.0);
  for (const ZDerivatives* z : parts_.z_sources) z->calcZDot(s, zdot);
}

}  // namespace shearer
