// The right-hand side dy/dt of the system in operator form: realize to Velocity, sum the force
// elements into preallocated arrays, and get the accelerations from Simbody's matter
// operators, without realizing Dynamics and Acceleration (their cache bookkeeping costs more
// than the dynamics of a nine-body train). Agrees with realize(Acceleration) to round-off
// (tests/system/test_operator_rhs.cpp); the fixed-step loop uses it for the stage evaluations.
#pragma once

#include <Simbody.h>

#include <vector>

#include "forces/z_derivatives.h"

namespace shearer {

/// Everything that contributes to the system's derivatives.
struct RhsParts {
  /// Force elements written as Force::Custom implementations (called directly; never
  /// disabled).
  std::vector<const SimTK::Force::Custom::Implementation*> custom;
  /// Other force elements, through their handles (skipped while disabled). In the
  /// constant-mass form they must read state variables only, no realized stage.
  std::vector<SimTK::Force> others;
  /// Elements that own continuous state z.
  std::vector<const ZDerivatives*> z_sources;
  /// Every force element applies mobility forces only, from q, u, z, t and discrete state
  /// (no body forces, nothing from a realized cache): the generalized mesh form.
  bool mobility_forces_only = false;
};

/// dy/dt = (N u, M^-1 (f_applied - f_inertial), dz/dt) for a system whose matter subsystem
/// has no constraints and no prescribed motion.
///
/// Two forms, chosen at construction:
/// - constant mass: when every mobility is a Pin (qdot = u), the mass matrix does not depend
///   on q (true for parallel-axis trains with the planets on the carrier: the kinetic energy
///   is a quadratic form in u alone, docs/theory.md section 1, so the inertial forces vanish
///   too) and the forces are mobility forces only, M^-1 is computed once and an evaluation is
///   the force elements plus one matrix-vector product: no kinematics at all;
/// - general: realize to Velocity, then calcResidualForceIgnoringConstraints and
///   multiplyByMInv.
class OperatorRhs {
 public:
  /// `parts` must cover every force of the system's force subsystem (checked by the caller's
  /// test) and every z. `s`: a state of the system (realized to at least Stage::Instance),
  /// used to decide the form and to compute the constant mass matrix.
  OperatorRhs(const SimTK::MultibodySystem& system, RhsParts parts, const SimTK::State& s);

  /// Writes dy/dt for `s` (time, Y and discrete variables set) into `ydot` (s.getNY()
  /// entries, in the order of State::getY()). Units: those of y per s. The general form
  /// realizes `s` to Stage::Velocity; the constant-mass form realizes nothing (its elements
  /// read state variables only).
  void calc(const SimTK::State& s, double* ydot) const;

  /// True when the constant-mass form is in use.
  bool hasConstantMass() const { return !m_inv_.empty(); }

 private:
  const SimTK::MultibodySystem& system_;
  const SimTK::SimbodyMatterSubsystem& matter_;
  RhsParts parts_;
  // Preallocated work arrays (calc() is const and single-threaded per instance).
  mutable SimTK::Vector_<SimTK::SpatialVec> body_, body_other_;
  mutable SimTK::Vector_<SimTK::Vec3> particle_, particle_other_;
  mutable SimTK::Vector mobility_, mobility_other_, residual_, udot_;
  mutable SimTK::Vector no_udot_;
  /// M^-1, row-major nu x nu (empty: the general form).
  std::vector<double> m_inv_;
};

}  // namespace shearer
