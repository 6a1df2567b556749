// Squirrel-cage induction machine in the stationary alpha-beta frame (docs/theory.md section 5), as
// plain functions over a parameter struct, plus the steady-state per-phase equivalent circuit.
// No Simbody here: the adapter is induction_motor_element.h, with the supply adapters
// dtc_induction_motor.h (inverter) and grid_induction_motor.h (direct on line).
#pragma once

#include <complex>

namespace shearer {

/// A space vector (or any two-axis quantity) in the stationary alpha-beta frame.
struct AlphaBeta {
  double alpha = 0;  ///< alpha (phase-a) axis component
  double beta = 0;   ///< beta axis component, 90 electrical degrees ahead of alpha
};

/// Euclidean magnitude sqrt(alpha^2 + beta^2).
double magnitude(const AlphaBeta& x);

/// Parameters of the machine, rotor referred to the stator, per phase (star equivalent of
/// the winding the model is written for). SI units.
struct InductionMachineParams {
  double R_s = 0;   ///< stator resistance, ohm, > 0
  double R_r = 0;   ///< rotor resistance referred to the stator, ohm, > 0
  double L_ls = 0;  ///< stator leakage inductance, H, > 0
  double L_lr = 0;  ///< rotor leakage inductance referred to the stator, H, > 0
  double L_m = 0;   ///< magnetizing inductance, H, > 0
  int p = 0;        ///< pole pairs, >= 1

  /// Throws std::invalid_argument naming the parameter and its value when out of range.
  void validate() const;
  /// Stator self inductance L_ls + L_m, H.
  double L_s() const { return L_ls + L_m; }
  /// Rotor self inductance L_lr + L_m, H.
  double L_r() const { return L_lr + L_m; }
  /// Leakage coefficient sigma = 1 - L_m^2 / (L_s L_r), -.
  double sigma() const { return 1.0 - L_m * L_m / (L_s() * L_r()); }
};

/// The four flux linkages, the machine's continuous state, Wb.
struct MachineFluxes {
  AlphaBeta psi_s;  ///< stator flux linkage
  AlphaBeta psi_r;  ///< rotor flux linkage referred to the stator
};

/// Stator and rotor currents (amplitude-invariant space vectors: |i_s| is the phase peak), A.
struct MachineCurrents {
  AlphaBeta i_s;  ///< stator current
  AlphaBeta i_r;  ///< rotor current referred to the stator
};

/// Inverts psi_s = L_s i_s + L_m i_r, psi_r = L_m i_s + L_r i_r.
MachineCurrents calcCurrents(const InductionMachineParams& m, const MachineFluxes& psi);

/// Flux derivatives, Wb/s:
///   d psi_s/dt = v_s - R_s i_s,   d psi_r/dt = -R_r i_r + j p w_m psi_r
/// v_s: stator voltage space vector, V; w_m: mechanical rotor speed, rad/s.
MachineFluxes calcFluxDerivatives(const InductionMachineParams& m, const MachineFluxes& psi,
                                  const MachineCurrents& i, const AlphaBeta& v_s, double w_m);

/// Electromagnetic torque on the rotor T_e = 1.5 p (psi_s_alpha i_s_beta - psi_s_beta
/// i_s_alpha), N m; positive accelerates the rotor counter-clockwise about +z.
double calcTorque(const InductionMachineParams& m, const AlphaBeta& psi_s, const AlphaBeta& i_s);

/// Electrical input power 1.5 (v_s . i_s), W (all three phases).
double calcInputPower(const AlphaBeta& v_s, const AlphaBeta& i_s);

/// Copper loss 1.5 (R_s |i_s|^2 + R_r |i_r|^2), W, >= 0.
double calcCopperLoss(const InductionMachineParams& m, const MachineCurrents& i);

/// Magnetic field energy 0.75 (psi_s . i_s + psi_r . i_r), J, >= 0.
double calcMagneticEnergy(const MachineFluxes& psi, const MachineCurrents& i);

/// Phase quantities a, b, c from a space vector (inverse amplitude-invariant Clarke):
/// x_a = alpha, x_b = -alpha/2 + sqrt(3)/2 beta, x_c = -alpha/2 - sqrt(3)/2 beta.
struct PhaseValues {
  double a = 0, b = 0, c = 0;
};
PhaseValues toPhases(const AlphaBeta& x);

/// One operating point of the steady-state per-phase T-circuit:
///   Z = R_s + j X_ls + (j X_m || (R_r/s + j X_lr)),  X = w_e L,  I_s = V_ph / Z,
///   T_e = 3 |I_r|^2 (R_r/s) / (w_e/p).
struct EquivalentCircuitPoint {
  double slip = 0;           ///< s = (w_e/p - w_m) / (w_e/p), -
  double w_m = 0;            ///< rotor speed, rad/s
  double T_e = 0;            ///< torque, N m
  double I_s_rms = 0;        ///< stator phase current, A RMS
  double I_r_rms = 0;        ///< rotor phase current referred to the stator, A RMS
  double P_in = 0;           ///< electrical input, W
  double power_factor = 0;   ///< cos(phi), -
  std::complex<double> I_s;  ///< stator current phasor (voltage phasor real), A RMS
  std::complex<double> I_r;  ///< rotor current phasor, A RMS
};

/// Equivalent circuit at phase voltage V_ph_rms (V RMS, across one winding of the model),
/// supply frequency f_e (Hz, > 0) and slip (any real; 0 gives no rotor current).
EquivalentCircuitPoint calcEquivalentCircuit(const InductionMachineParams& m, double V_ph_rms,
                                             double f_e, double slip);

/// Slip of the stable (low-slip) branch at which the equivalent circuit gives torque T_e
/// (N m, >= 0). Throws std::invalid_argument when T_e exceeds the pull-out torque.
double solveSlipForTorque(const InductionMachineParams& m, double V_ph_rms, double f_e, double T_e);

/// A steady sinusoidal operating point in the stationary frame, at the instant given.
struct MachineSteadyState {
  MachineFluxes psi;  ///< fluxes at the instant, Wb
  MachineCurrents i;  ///< currents at the instant, A
  AlphaBeta v_s;      ///< stator voltage at the instant, V
  double w_e = 0;     ///< electrical (stator) angular frequency, rad/s
  double T_e = 0;     ///< torque, N m
};

/// Steady state with stator-flux magnitude psi_s_mag (Wb, > 0), torque T_e (N m) and speed
/// w_m (rad/s), at the instant when psi_s lies on the alpha axis. Throws
/// std::invalid_argument when |T_e| exceeds the pull-out torque at that flux.
MachineSteadyState calcSteadyStateAtFlux(const InductionMachineParams& m, double psi_s_mag,
                                         double T_e, double w_m);

/// Steady state under v_s = v_peak e^{j theta}, theta = w_e t + phase, at the instant when the
/// voltage angle is `voltage_angle` (rad); v_peak: phase peak, V; w_e: rad/s; w_m: rad/s.
MachineSteadyState calcSteadyStateAtVoltage(const InductionMachineParams& m, double v_peak,
                                            double w_e, double w_m, double voltage_angle);

}  // namespace shearer
