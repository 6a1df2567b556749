// Simbody adapter of the induction motor (docs/theory.md section 5) with its supply: the DTC
// inverter of docs/theory.md section 6 or the grid, direct on line.
#pragma once

#include <Simbody.h>

#include <array>

#include "forces/dtc_controller.h"
#include "forces/induction_machine.h"
#include "forces/linear_ramp.h"
#include "forces/rms_meter.h"
#include "forces/z_derivatives.h"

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

/// The drive's own scenario ramp of the speed reference (as IdealSpeedDrive has one): a
/// LinearRamp held as a discrete state and fed to the controller every T_speed by a
/// PeriodicEventHandler registered after the controller's sampler.
struct DtcReferenceRamp {
  bool enabled = false;  ///< false: no ramp (setSpeedRamp refuses)
  double w_ref0 = 0;     ///< value of the ramp before any command, rad/s
};

/// Induction motor driving one Pin mobilizer, as a Force::Custom.
///
/// State: z = (psi_s_alpha, psi_s_beta, psi_r_alpha, psi_r_beta) in Wb (docs/theory.md section 5),
/// plus the integrated electrical input energy E_in and copper-loss energy E_cu in J, all allocated
/// in the force subsystem. Equations, with w_m = u of the motor body (rad/s, counter-clockwise
/// about +z positive):
///   d psi_s/dt = v_s - R_s i_s,   d psi_r/dt = -R_r i_r + j p w_m psi_r,
///   psi_s = L_s i_s + L_m i_r,    psi_r = L_m i_s + L_r i_r,
///   T_e = 1.5 p (psi_s_alpha i_s_beta - psi_s_beta i_s_alpha), applied as a mobility force
///         (N m) on the motor body, positive accelerating it counter-clockwise;
///   dE_in/dt = 1.5 v_s . i_s,   dE_cu/dt = 1.5 (R_s |i_s|^2 + R_r |i_r|^2).
/// Energy: E_in = W_mech + E_cu + W_mag(t) - W_mag(0), with W_mech = integral of T_e w_m and
/// W_mag = 0.75 (psi_s . i_s + psi_r . i_r). calcPotentialEnergy() returns 0: the magnetic
/// energy is reported by calcMagneticEnergy(), not as mechanical potential energy.
///
/// Supplies:
/// - DTC inverter: a SimTK::PeriodicEventHandler added to the System samples the state every
///   T_s (the first sample at t = 0) and runs stepDtc(); the switch states, the estimator, the
///   speed PI, the rate limiter, the torque/speed references and the RMS meter are discrete
///   state variables, so a State copy is a full snapshot. Between samples v_s is held.
/// - Grid: v_s from GridSupply; if t_on > 0 a scheduled event stops the integrator at t_on
///   and switches the supply on (a discrete flag), so no step straddles the discontinuity.
///   The RMS meter, if any, is sampled every T_meter with the grid frequency.
///
/// The implementation is owned by the Force::Custom (and so by the System); keep the
/// reference add() returns for as long as the System lives. Currents are winding currents.
/// Setters and getters need the State realized to Stage::Model (they read z, u and the
/// discrete variables directly, never a cache entry).
class DtcInductionMotor : public SimTK::Force::Custom::Implementation, public ZDerivatives {
 public:
  enum class Supply { Inverter, Grid };

  /// Who takes the controller samples.
  enum class Sampling {
    EventHandler,  ///< a PeriodicEventHandler added to the System (use a TimeStepper)
    External       ///< the caller, by sampleController() every T_s in its own loop
  };

  /// Adds the motor fed by the DTC inverter. `motor` must have one mobility (a Pin about z).
  /// The speed reference starts at 0 rad/s; the fluxes at 0 (a demagnetized machine).
  static DtcInductionMotor& add(SimTK::GeneralForceSubsystem& forces,
                                const SimTK::MobilizedBody& motor,
                                const InductionMachineParams& machine, const DtcParams& dtc,
                                Sampling sampling = Sampling::EventHandler,
                                const DtcReferenceRamp& ramp = DtcReferenceRamp{});
  /// Adds the motor on the grid, direct on line.
  static DtcInductionMotor& add(SimTK::GeneralForceSubsystem& forces,
                                const SimTK::MobilizedBody& motor,
                                const InductionMachineParams& machine, const GridSupply& grid);

  // ---- setup and commands (write a State) ----------------------------------------------

  /// Speed reference w_ref (rad/s) the rate limiter moves toward; selects speed control.
  /// Coming from torque control, the PI integral takes the present torque reference and the
  /// ramped reference the present speed (bumpless). With a reference ramp, the ramp is held
  /// constant at w_ref from now on. Inverter only.
  void setSpeedReference(SimTK::State& s, double w_ref) const;
  /// Ramps the reference ramp from its value at t0 to w1 (rad/s) at t1 (s); the ramp feeds
  /// the controller every T_speed while it runs and once after its end. Needs the reference
  /// ramp (DtcReferenceRamp::enabled).
  void setSpeedRamp(SimTK::State& s, double t0, double t1, double w1) const;
  /// True when the element holds a reference ramp.
  bool hasReferenceRamp() const { return ramp_.enabled; }
  /// Torque reference (N m, limited to +-T_max) with the speed loop off. Inverter only.
  void setTorqueReference(SimTK::State& s, double T_ref) const;
  /// Sets the four fluxes, Wb.
  void setFluxes(SimTK::State& s, const MachineFluxes& psi) const;
  /// Inverter: puts the drive in the steady state of speed w_m (rad/s) under load T_load
  /// (N m): motor body u = w_m, machine fluxes with |psi_s| = the flux reference at w_m
  /// (psi_s on the alpha axis), estimator = true flux, speed reference and ramp = w_m,
  /// PI integral = T_load, RMS meter preloaded with the steady current. Counters zeroed.
  void initializeAtOperatingPoint(SimTK::State& s, double w_m, double T_load) const;
  /// Grid: sinusoidal steady state at speed w_m (rad/s) at the State's time (which must be
  /// >= t_on; the supply is marked switched on), u = w_m, RMS meter preloaded.
  void initializeGridSteadyState(SimTK::State& s, double w_m) const;
  /// Grid: switches the supply on or off now. The switch-on event at t_on calls this.
  void setGridSwitchedOn(SimTK::State& s, bool on) const;
  /// Restarts the switching-frequency counters (inverter) from this State's sample.
  void resetSwitchingCounters(SimTK::State& s) const;
  /// Takes one controller sample now (inverter) or one meter sample (grid). The event
  /// handler calls this; with Sampling::External call it yourself at t = k T_s, between
  /// Integrator::stepTo() calls, on Integrator::updAdvancedState() (docs/pitfalls.md #12, #13).
  void sampleController(SimTK::State& s) const;

  // ---- signals (read a State; no realization needed beyond Model) -------------------

  Supply getSupply() const { return supply_; }
  const InductionMachineParams& getMachineParams() const { return machine_; }
  /// Inverter parameters (meaningful only for the inverter supply).
  const DtcParams& getDtcParams() const { return dtc_; }
  const GridSupply& getGridSupply() const { return grid_; }

  /// The four fluxes, Wb.
  MachineFluxes getFluxes(const SimTK::State& s) const;
  /// Stator and rotor currents, A.
  MachineCurrents calcCurrents(const SimTK::State& s) const;
  /// Winding currents i_a, i_b, i_c, A (i_a = i_s_alpha).
  PhaseValues calcPhaseCurrents(const SimTK::State& s) const;
  /// Line currents, A: the winding currents in star, winding k minus winding k-1 in delta.
  PhaseValues calcLineCurrents(const SimTK::State& s) const;
  /// |i_s| = phase peak, A.
  double calcStatorCurrentMagnitude(const SimTK::State& s) const;
  /// |psi_s| of the machine, Wb.
  double calcTrueFluxMagnitude(const SimTK::State& s) const;
  /// Electromagnetic torque T_e on the motor body, N m.
  double calcTorque(const SimTK::State& s) const;
  /// Stator voltage space vector now, V.
  AlphaBeta calcSupplyVoltage(const SimTK::State& s) const;
  /// Electrical input 1.5 v_s . i_s, W.
  double calcInputPower(const SimTK::State& s) const;
  /// Copper loss, W.
  double calcCopperLoss(const SimTK::State& s) const;
  /// Mechanical power T_e w_m delivered to the motor body, W.
  double calcMechanicalPower(const SimTK::State& s) const;
  /// Magnetic energy, J.
  double calcMagneticEnergy(const SimTK::State& s) const;
  /// Integrated electrical input since the start, J.
  double getInputEnergy(const SimTK::State& s) const;
  /// Integrated copper loss since the start, J.
  double getCopperLossEnergy(const SimTK::State& s) const;

  /// Filtered RMS of i_a, A (NaN without a meter): the measured current signal.
  double getFilteredRmsCurrent(const SimTK::State& s) const;
  /// Windowed RMS of i_a before the filter, A (NaN without a meter).
  double getWindowRmsCurrent(const SimTK::State& s) const;

  /// The controller's full state at its last sample (inverter only).
  const DtcState& getDtcState(const SimTK::State& s) const;
  /// |psi| of the estimator, Wb (inverter only).
  double getEstimatedFluxMagnitude(const SimTK::State& s) const;
  /// Torque estimate at the last sample, N m (inverter only).
  double getEstimatedTorque(const SimTK::State& s) const;
  /// Estimated stator frequency, Hz (inverter; the grid frequency on the grid).
  double getEstimatedStatorFrequency(const SimTK::State& s) const;
  /// Sector 1..6 at the last sample (inverter only).
  int getSector(const SimTK::State& s) const;
  /// Held switch states (inverter only).
  InverterSwitches getSwitches(const SimTK::State& s) const;
  /// Mean switching frequency per leg, averaged over the three legs, Hz (inverter only).
  double getMeanSwitchingFrequency(const SimTK::State& s) const;
  /// Switching frequency of leg 0..2 (a, b, c), Hz (inverter only).
  double getLegSwitchingFrequency(const SimTK::State& s, int leg) const;
  /// Speed reference as set, rad/s (inverter only).
  double getSpeedReference(const SimTK::State& s) const;
  /// Rate-limited speed reference the PI sees, rad/s (inverter only).
  double getRampedSpeedReference(const SimTK::State& s) const;
  /// True when the grid supply is switched on (grid only).
  bool isGridSwitchedOn(const SimTK::State& s) const;
  /// Torque reference, N m (inverter only).
  double getTorqueReference(const SimTK::State& s) const;

  // ---- Force::Custom::Implementation -----------------------------------------------------

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces,
                 SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  void realizeTopology(SimTK::State& s) const override;
  void realizeAcceleration(const SimTK::State& s) const override;
  /// dz/dt of the four fluxes and the two energies (ZDerivatives).
  void calcZDot(const SimTK::State& s, double* zdot) const override;

  /// Number of continuous state variables: psi_s, psi_r (alpha, beta), E_in, E_cu.
  static constexpr int kZCount = 6;

 private:
  DtcInductionMotor(const SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& motor,
                    const InductionMachineParams& machine, Supply supply, const DtcParams& dtc,
                    const GridSupply& grid, const DtcReferenceRamp& ramp);
  class RampUpdater;

  /// The controller's speed command (what setSpeedReference does besides the ramp).
  void commandSpeedReference(SimTK::State& s, double w_ref) const;
  LinearRamp& updRamp(SimTK::State& s) const;
  const LinearRamp& getRamp(const SimTK::State& s) const;

  void requireInverter(const char* what) const;
  double getSpeed(const SimTK::State& s) const;
  DtcState& updDtcState(SimTK::State& s) const;
  RmsMeter& updMeter(SimTK::State& s) const;
  const RmsMeter* findMeter(const SimTK::State& s) const;

  /// dz/dt of the z entries, in their order (from a State realized to Velocity).
  std::array<double, kZCount> calcZRates(const SimTK::State& s) const;

  SimTK::SubsystemIndex forces_index_;
  SimTK::MobilizedBody motor_;
  InductionMachineParams machine_;
  Supply supply_;
  DtcParams dtc_;
  GridSupply grid_;
  DtcReferenceRamp ramp_;
  bool has_meter_ = false;
  RmsMeterParams meter_params_;

  // Topology cache.
  mutable SimTK::ZIndex z_index_;
  mutable SimTK::DiscreteVariableIndex dtc_index_;
  mutable SimTK::DiscreteVariableIndex meter_index_;
  mutable SimTK::DiscreteVariableIndex grid_on_index_;
  mutable SimTK::DiscreteVariableIndex ramp_index_;
};

}  // namespace shearer
