// The induction motor as a Simbody force element (docs/theory.md section 5): the machine's
// state and law, shared by its two supplies (forces/dtc_induction_motor.h: the DTC inverter;
// forces/grid_induction_motor.h: the grid, direct on line).
#pragma once

#include <Simbody.h>

#include <array>

#include "forces/induction_machine.h"
#include "forces/pin_coordinate.h"
#include "forces/rms_meter.h"
#include "forces/z_derivatives.h"

namespace shearer {

/// Induction motor driving one Pin mobilizer, as a Force::Custom; the supply (the stator
/// voltage) comes from the adapter that derives from it.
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
/// An RMS meter of winding current a (forces/rms_meter.h), when the supply has one, is a
/// discrete state sampled by the adapter.
///
/// The implementation is owned by the Force::Custom (and so by the System); keep the
/// reference add() returns for as long as the System lives. Currents are winding currents.
/// Setters and getters need the State realized to Stage::Model (they read z, u and the
/// discrete variables directly, never a cache entry).
class InductionMotorElement : public SimTK::Force::Custom::Implementation, public ZDerivatives {
 public:
  /// Number of continuous state variables: psi_s, psi_r (alpha, beta), E_in, E_cu.
  static constexpr int kZCount = 6;

  // ---- setup (writes a State) ------------------------------------------------------------

  /// Sets the four fluxes, Wb.
  void setFluxes(SimTK::State& s, const MachineFluxes& psi) const;

  // ---- signals (read a State; no realization needed beyond Model) -------------------

  /// The machine's parameters (ohm, H, pole pairs), as validated at construction.
  const InductionMachineParams& getMachineParams() const { return machine_; }
  /// The four fluxes, Wb.
  MachineFluxes getFluxes(const SimTK::State& s) const;
  /// Stator and rotor currents, A.
  MachineCurrents calcCurrents(const SimTK::State& s) const;
  /// Winding currents i_a, i_b, i_c, A (i_a = i_s_alpha).
  PhaseValues calcPhaseCurrents(const SimTK::State& s) const;
  /// Line currents, A: the winding currents unless the supply connects the windings in
  /// delta (then winding k minus winding k-1).
  virtual PhaseValues calcLineCurrents(const SimTK::State& s) const;
  /// |i_s| = phase peak, A.
  double calcStatorCurrentMagnitude(const SimTK::State& s) const;
  /// |psi_s| of the machine, Wb.
  double calcTrueFluxMagnitude(const SimTK::State& s) const;
  /// Electromagnetic torque T_e on the motor body, N m.
  double calcTorque(const SimTK::State& s) const;
  /// Stator voltage space vector now, V (the supply's).
  virtual AlphaBeta calcSupplyVoltage(const SimTK::State& s) const = 0;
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

  // ---- Force::Custom::Implementation -----------------------------------------------------

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces,
                 SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  /// Allocates z, the supply's discrete state (allocateSupplyState) and the meter.
  void realizeTopology(SimTK::State& s) const override;
  /// Finds the places of the body's q and u in the State (PinCoordinate).
  void realizeModel(SimTK::State& s) const override;
  void realizeAcceleration(const SimTK::State& s) const override;
  /// dz/dt of the four fluxes and the two energies (ZDerivatives).
  void calcZDot(const SimTK::State& s, double* zdot) const override;

 protected:
  /// Validates `machine` (std::invalid_argument naming the value). `motor` must have one
  /// mobility (a Pin about z).
  InductionMotorElement(const SimTK::GeneralForceSubsystem& forces,
                        const SimTK::MobilizedBody& motor, const InductionMachineParams& machine);

  /// Gives the element an RMS meter with these parameters (validated); call from the
  /// adapter's constructor.
  void setMeter(const RmsMeterParams& params);
  /// True when setMeter() gave the element an RMS meter.
  bool hasMeter() const { return has_meter_; }
  /// Allocates the supply's discrete variables (before the meter's).
  virtual void allocateSupplyState(SimTK::State& s) const = 0;

  /// Rotor speed w_m, rad/s.
  double getSpeed(const SimTK::State& s) const;
  /// Sets the fluxes, zeroes E_in and E_cu, and sets the rotor speed u = w_m (rad/s).
  void setMachineState(SimTK::State& s, const MachineFluxes& psi, double w_m) const;
  /// The meter's discrete state, for sampling and preloading (needs hasMeter()).
  RmsMeter& updMeter(SimTK::State& s) const;
  /// The force subsystem that holds the element's state.
  SimTK::SubsystemIndex getForcesIndex() const { return forces_index_; }

 private:
  const RmsMeter* findMeter(const SimTK::State& s) const;
  /// dz/dt of the z entries, in their order (from a State realized to Velocity).
  std::array<double, kZCount> calcZRates(const SimTK::State& s) const;

  SimTK::SubsystemIndex forces_index_;
  SimTK::MobilizedBody motor_;
  mutable PinCoordinate motor_pin_;  ///< q and u of motor_
  InductionMachineParams machine_;
  bool has_meter_ = false;
  RmsMeterParams meter_params_;

  // Topology cache.
  mutable SimTK::ZIndex z_index_;
  mutable SimTK::DiscreteVariableIndex meter_index_;
};

}  // namespace shearer
