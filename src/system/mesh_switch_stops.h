// Integrator steps that end at the mesh-stiffness switches.
//
// The rectangular k(xi) of forces/gear_mesh.h jumps where frac(xi) crosses 0 and eps - 1. A
// fixed step with a jump inside integrates it with the stage weights of its method: an O(h)
// error per switch, the largest step error of the train (scheme 1 over 1.2 s, RK3: the drum
// acceleration RMS changes by 13 % between steps of 10 and 5 us with the jumps inside the
// steps, by 0.0006 % with these stops; with every mesh at its mean stiffness the outputs agree
// to 1e-6 either way). This scheduled event handler makes the run loop end a step just
// before and just after each switch, so the jump falls inside a step of kSwitchBracket.
#pragma once

#include <Simbody.h>

#include <vector>

#include "forces/gear_mesh.h"
#include "forces/pin_coordinate.h"

namespace shearer {

/// Steps end this long before and after a switch, s. Above the prediction error at
/// kSwitchNear (half the relative acceleration over the relative speed, about 1e3 /s for the
/// sun-planet meshes in cutting, times kSwitchNear^2: 5e-10 s) and far below any step.
constexpr double kSwitchBracket = 2e-9;
/// Within this time of a switch its predicted time is used as is, s.
constexpr double kSwitchNear = 1e-6;
/// Further away, a step ends this fraction of the way short of the predicted switch, where
/// the prediction is made again (its error there is about 1 % of the distance for a 20 us
/// step, and shrinks with the square of the distance).
constexpr double kSwitchApproach = 0.05;

/// The switch stops of a set of meshes. The time of a switch is predicted from xi and its
/// rate at the present state (the handler does nothing at the stop itself: the mesh law
/// switches by itself as xi passes).
class MeshSwitchStops : public SimTK::ScheduledEventHandler {
 public:
  /// Adds a mesh whose cycle is read from `gear` (measured from `frame` when
  /// gear_absolute and the frame is not Ground). Meshes that never switch (equal
  /// stiffnesses, or a contact ratio with no single/double alternation) are left out.
  void add(const SimTK::MobilizedBody& gear, const SimTK::MobilizedBody& frame, bool gear_absolute,
           const GearMesh& mesh);
  /// No mesh switches.
  bool empty() const { return groups_.empty(); }

  /// Number of stops taken so far (handler calls), for the benchmark.
  long stops() const { return stops_; }

  SimTK::Real getNextEventTime(const SimTK::State& s, bool includeCurrentTime) const override;
  void handleEvent(SimTK::State&, SimTK::Real, bool&) const override { ++stops_; }

  /// Time from now to the next stop, s, for a mesh at cycle xi (cycles) moving at xi_dot
  /// (cycles/s), whose double contact spans frac(xi) in [0, duty). Never below
  /// kSwitchBracket, so a stop is never now (it would repeat).
  static double timeToStop(double xi, double xi_dot, double duty);

 private:
  struct Mesh {
    double sign_z;  ///< -z_1 for an internal mesh, else z_1
    double gamma;   ///< phase, cycles
    double duty;    ///< double-contact share eps - 1, in (0, 1)
  };
  /// Meshes whose cycle is read from the same coordinates (one read per group: a mobilized
  /// body's accessors cost more than the arithmetic).
  struct Group {
    SimTK::MobilizedBody gear, frame;
    bool relative;
    std::vector<Mesh> meshes;
    /// q and u of gear and frame, read from their places in the State (found at the first
    /// call, when the system has realized Model).
    PinCoordinate gear_pin, frame_pin;
  };
  /// Finds the coordinates' places once.
  void findCoordinates(const SimTK::State& s) const;
  mutable std::vector<Group> groups_;
  mutable bool found_ = false;
  mutable long stops_ = 0;
};

}  // namespace shearer
