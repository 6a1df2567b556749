// The right-hand side dy/dt of the system in operator form: realize to Velocity, sum the force
// elements into preallocated arrays, and get the accelerations from Simbody's matter
// operators, without realizing Dynamics and Acceleration (their cache bookkeeping costs more
// than the dynamics of a nine-body train). Agrees with realize(Acceleration) to round-off
// (tests/sim/test_operator_rhs.cpp); the fixed-step loop uses it for the stage evaluations.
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
  /// Other force elements, through their handles (skipped while disabled).
  std::vector<SimTK::Force> others;
  /// Elements that own continuous state z.
  std::vector<const ZDerivatives*> z_sources;
};

/// dy/dt = (N u, M^-1 (f_applied - f_inertial), dz/dt) for a system whose matter subsystem
/// has no constraints and no prescribed motion.
class OperatorRhs {
 public:
  /// `parts` must cover every force of the system's force subsystem (checked by the caller's
  /// test) and every z.
  OperatorRhs(const SimTK::MultibodySystem& system, RhsParts parts);

  /// Realizes `s` (time, Y and discrete variables set) to Stage::Velocity and writes dy/dt
  /// into `ydot` (s.getNY() entries, in the order of State::getY()). Units: those of y per s.
  void calc(const SimTK::State& s, double* ydot) const;

 private:
  const SimTK::MultibodySystem& system_;
  const SimTK::SimbodyMatterSubsystem& matter_;
  RhsParts parts_;
  // Preallocated work arrays (calc() is const and single-threaded per instance).
  mutable SimTK::Vector_<SimTK::SpatialVec> body_, body_other_;
  mutable SimTK::Vector_<SimTK::Vec3> particle_, particle_other_;
  mutable SimTK::Vector mobility_, mobility_other_, residual_, udot_;
  mutable SimTK::Vector no_udot_;
};

}  // namespace shearer
