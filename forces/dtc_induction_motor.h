// The induction motor on the DTC inverter of docs/theory.md section 6: the inverter adapter
// of the motor element (forces/induction_motor_element.h).
#pragma once

#include <Simbody.h>

#include "forces/dtc_controller.h"
#include "forces/induction_motor_element.h"
#include "forces/linear_ramp.h"

namespace shearer {

/// The drive's own scenario ramp of the speed reference (as IdealSpeedDrive has one): a
/// LinearRamp held as a discrete state and fed to the controller every T_speed by a
/// PeriodicEventHandler registered after the controller's sampler.
struct DtcReferenceRamp {
  bool enabled = false;  ///< false: no ramp (setSpeedRamp refuses)
  double w_ref0 = 0;     ///< value of the ramp before any command, rad/s
};

/// Induction motor fed by the DTC inverter.
///
/// A SimTK::PeriodicEventHandler added to the System samples the state every T_s (the first
/// sample at t = 0) and runs stepDtc(); the switch states, the estimator, the speed PI, the
/// rate limiter, the torque/speed references, the RMS meter (sampled with the estimated
/// stator frequency) and the optional reference ramp are discrete state variables, so a
/// State copy is a full snapshot. Between samples v_s is held.
class DtcInductionMotor : public InductionMotorElement {
 public:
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

  // ---- setup and commands (write a State) ----------------------------------------------

  /// Speed reference w_ref (rad/s) the rate limiter moves toward; selects speed control.
  /// Coming from torque control, the PI integral takes the present torque reference and the
  /// ramped reference the present speed (bumpless). With a reference ramp, the ramp is held
  /// constant at w_ref from now on.
  void setSpeedReference(SimTK::State& s, double w_ref) const;
  /// Ramps the reference ramp from its value at t0 to w1 (rad/s) at t1 (s); the ramp feeds
  /// the controller every T_speed while it runs and once after its end. Needs the reference
  /// ramp (DtcReferenceRamp::enabled).
  void setSpeedRamp(SimTK::State& s, double t0, double t1, double w1) const;
  /// True when the element holds a reference ramp.
  bool hasReferenceRamp() const { return ramp_.enabled; }
  /// Torque reference (N m, limited to +-T_max) with the speed loop off.
  void setTorqueReference(SimTK::State& s, double T_ref) const;
  /// Puts the drive in the steady state of speed w_m (rad/s) under load T_load (N m): motor
  /// body u = w_m, machine fluxes with |psi_s| = the flux reference at w_m (psi_s on the
  /// alpha axis), estimator = true flux, speed reference and ramp = w_m, PI integral =
  /// T_load, RMS meter preloaded with the steady current. Counters zeroed.
  void initializeAtOperatingPoint(SimTK::State& s, double w_m, double T_load) const;
  /// Restarts the switching-frequency counters from this State's sample.
  void resetSwitchingCounters(SimTK::State& s) const;
  /// Takes one controller sample now (and one meter sample). The event handler calls this;
  /// with Sampling::External call it yourself at t = k T_s, between Integrator::stepTo()
  /// calls, on Integrator::updAdvancedState() (docs/pitfalls.md #12, #13).
  void sampleController(SimTK::State& s) const;

  // ---- signals (read a State; no realization needed beyond Model) -------------------

  /// Inverter parameters (SI units, DtcParams), as validated at construction.
  const DtcParams& getDtcParams() const { return dtc_; }
  /// Inverter voltage of the held switch states, V.
  AlphaBeta calcSupplyVoltage(const SimTK::State& s) const override;
  /// The controller's full state at its last sample.
  const DtcState& getDtcState(const SimTK::State& s) const;
  /// |psi| of the estimator, Wb.
  double getEstimatedFluxMagnitude(const SimTK::State& s) const;
  /// Torque estimate at the last sample, N m.
  double getEstimatedTorque(const SimTK::State& s) const;
  /// Estimated stator frequency, Hz.
  double getEstimatedStatorFrequency(const SimTK::State& s) const;
  /// Sector 1..6 at the last sample.
  int getSector(const SimTK::State& s) const;
  /// Held switch states.
  InverterSwitches getSwitches(const SimTK::State& s) const;
  /// Mean switching frequency per leg, averaged over the three legs, Hz.
  double getMeanSwitchingFrequency(const SimTK::State& s) const;
  /// Switching frequency of leg 0..2 (a, b, c), Hz.
  double getLegSwitchingFrequency(const SimTK::State& s, int leg) const;
  /// Speed reference as set, rad/s.
  double getSpeedReference(const SimTK::State& s) const;
  /// Rate-limited speed reference the PI sees, rad/s.
  double getRampedSpeedReference(const SimTK::State& s) const;
  /// Torque reference, N m.
  double getTorqueReference(const SimTK::State& s) const;

 protected:
  void allocateSupplyState(SimTK::State& s) const override;

 private:
  DtcInductionMotor(const SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& motor,
                    const InductionMachineParams& machine, const DtcParams& dtc,
                    const DtcReferenceRamp& ramp);
  class RampUpdater;

  /// The controller's speed command (what setSpeedReference does besides the ramp).
  void commandSpeedReference(SimTK::State& s, double w_ref) const;
  DtcState& updDtcState(SimTK::State& s) const;
  LinearRamp& updRamp(SimTK::State& s) const;
  const LinearRamp& getRamp(const SimTK::State& s) const;

  DtcParams dtc_;
  DtcReferenceRamp ramp_;

  // Topology cache.
  mutable SimTK::DiscreteVariableIndex dtc_index_;
  mutable SimTK::DiscreteVariableIndex ramp_index_;
};

}  // namespace shearer
