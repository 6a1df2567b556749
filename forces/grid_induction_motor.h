// The induction motor on the grid, direct on line (docs/theory.md section 5): the grid
// adapter of the motor element (forces/induction_motor_element.h).
#pragma once

#include <Simbody.h>

#include "forces/grid_supply.h"
#include "forces/induction_motor_element.h"

namespace shearer {

/// Induction motor on the grid, direct on line.
///
/// v_s from GridSupply; if t_on > 0 a scheduled event stops the integrator at t_on and
/// switches the supply on (a discrete flag), so no step straddles the discontinuity. The RMS
/// meter, if any, is sampled every T_meter with the grid frequency.
class GridInductionMotor : public InductionMotorElement {
 public:
  /// Adds the motor on the grid, direct on line. `motor` must have one mobility (a Pin
  /// about z). The fluxes start at 0 (a demagnetized machine).
  static GridInductionMotor& add(SimTK::GeneralForceSubsystem& forces,
                                 const SimTK::MobilizedBody& motor,
                                 const InductionMachineParams& machine, const GridSupply& grid);

  // ---- setup and commands (write a State) ----------------------------------------------

  /// Sinusoidal steady state at speed w_m (rad/s) at the State's time (which must be
  /// >= t_on; the supply is marked switched on), u = w_m, RMS meter preloaded.
  void initializeSteadyState(SimTK::State& s, double w_m) const;
  /// Switches the supply on or off now. The switch-on event at t_on calls this.
  void setSwitchedOn(SimTK::State& s, bool on) const;
  /// Takes one meter sample now (the meter's event handler calls this).
  void sampleMeter(SimTK::State& s) const;

  // ---- signals (read a State; no realization needed beyond Model) -------------------

  /// The grid supply (V, Hz, s), as validated at construction.
  const GridSupply& getGridSupply() const { return grid_; }
  /// True when the supply is switched on.
  bool isSwitchedOn(const SimTK::State& s) const;
  /// The grid voltage on the windings now (0 before switch-on), V.
  AlphaBeta calcSupplyVoltage(const SimTK::State& s) const override;
  /// Line currents, A: the winding currents in star, winding k minus winding k-1 in delta.
  PhaseValues calcLineCurrents(const SimTK::State& s) const override;

 protected:
  void allocateSupplyState(SimTK::State& s) const override;

 private:
  GridInductionMotor(const SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& motor,
                     const InductionMachineParams& machine, const GridSupply& grid);

  GridSupply grid_;

  // Topology cache.
  mutable SimTK::DiscreteVariableIndex on_index_;
};

}  // namespace shearer
