// The induction motor on the grid, direct on line (docs/theory.md section 5): the grid
// adapter of the motor element (forces/induction_motor_element.h).
#pragma once

#include <Simbody.h>

#include "forces/induction_motor_element.h"

namespace shearer {

/// How the three windings are connected to the supply lines.
enum class WindingConnection { Star, Delta };

/// Direct-on-line grid supply (docs/theory.md section 5): line voltages v_a = sqrt(2) V_ph
/// cos(theta), v_b, v_c lagging by 120 and 240 degrees, theta = 2 pi f (t - t_on) + phase_on,
/// applied from t_on; before t_on the stator terminals are shorted (v_s = 0), which with the
/// usual zero initial flux is the same as open.
/// Star: each winding sees its phase voltage V_ph = V_line / sqrt(3), space vector
///   v_s = sqrt(2) V_ph e^{j theta}.
/// Delta: winding k sits between lines k and k+1 and sees v_k - v_(k+1), sqrt(3) times the
///   phase voltage, leading it by 30 degrees: v_s = sqrt(2) V_line e^{j (theta + pi/6)}.
///   The machine parameters are then per winding and the currents the model computes are
///   winding currents; line current A = winding a - winding c (calcLineCurrents).
struct GridSupply {
  double V_line_rms = 0;  ///< line-to-line voltage, V RMS, > 0
  double f = 50;          ///< frequency, Hz, > 0
  WindingConnection connection = WindingConnection::Star;
  double t_on = 0;        ///< switch-on time, s, >= 0
  double phase_on = 0;    ///< angle of the line-a voltage at t_on, rad
  double T_meter = 1e-4;  ///< sample period of the RMS meter, s (0: no meter, i_rms is NaN)

  /// Throws std::invalid_argument naming the parameter and its value when out of range.
  void validate() const;
  /// Peak of the winding voltage, |v_s|, V.
  double calcWindingVoltagePeak() const;
  /// Angle of v_s at t_on, rad (phase_on, plus pi/6 in delta).
  double calcWindingVoltageAngleAtSwitchOn() const;
};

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
