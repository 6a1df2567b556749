// The continuous-state derivatives of a force element that owns z, as a call: the run loop's
// operator-form right-hand side (src/system/operator_rhs.h) gets dz/dt without realizing the
// Dynamics and Acceleration stages. The element's own realize step writes the same numbers.
#pragma once

#include <Simbody.h>

namespace shearer {

/// A force element with continuous state variables z.
class ZDerivatives {
 public:
  virtual ~ZDerivatives() = default;
  /// Writes dz/dt of this element's z into `zdot`, the system's whole Z-derivative array
  /// (indexed as State::getZ()), from a State realized to Stage::Velocity. Units are the
  /// element's (Wb/s for fluxes, W for energies, N m/s for a PI integral).
  virtual void calcZDot(const SimTK::State& s, double* zdot) const = 0;
};

}  // namespace shearer
