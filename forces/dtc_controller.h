// Direct torque control of an induction machine fed by a two-level inverter
// (docs/theory.md section 6), as plain functions over a parameter struct and a small state struct.
// No Simbody here: the adapter that runs it at its own period is dtc_induction_motor.h.
//
// One controller sample, at t_k = k T_s, reads the stator current i_s(t_k) and the rotor speed
// w_m(t_k), and holds its switch outputs until t_(k+1) (zero-order hold, no computation delay):
//   1. speed loop, every T_speed (the first sample included): the speed reference moves toward
//      its target by at most ramp_max T_speed; PI on e = w_ref - w_m,
//      T_ref = clamp(Kp e + I, -T_max, T_max), I += Ki e T_speed unless the output is saturated
//      and e drives it further (conditional integration); I is kept within +-T_max.
//   2. stator-flux estimate psi += (v_held - R_s i_s) T_s (v_held: the voltage applied since the
//      previous sample; skipped on the first sample), or the machine's true flux (true_flux).
//   3. T_est = 1.5 p (psi_alpha i_beta - psi_beta i_alpha), |psi|, sector of angle(psi):
//      sector k = 1..6 spans (k-1) 60 deg -30 deg (inclusive) to (k-1) 60 deg + 30 deg.
//   4. flux reference psi_ref, or psi_ref w_base / |w_m| above the base speed |w_m| > w_base.
//   5. two-level flux comparator on e_psi = psi* - |psi| (band +-d_psi), three-level torque
//      comparator on e_T = T_ref - T_est (band +-d_T), then the Takahashi table.
//   6. inverter voltage v_s = (2/3) V_dc (S_a + S_b e^{j 2pi/3} + S_c e^{j 4pi/3}).
// Units: V, s, Wb, N m, rad/s; positive torque accelerates the rotor counter-clockwise (+z).
#pragma once

#include <array>

#include "forces/induction_machine.h"

namespace shearer {

/// The DTC sampling period a model gets when its drive does not give one (T_s), s; the
/// default fixed integrator step is the same, one step per controller sample.
inline constexpr double kDefaultDtcPeriod = 20e-6;

/// Parameters of the DTC drive (docs/theory.md section 6). Every value must be set: the
/// defaults of a model are the schema's (models/README.md, shearer:drive), and validate()
/// rejects the zeros a field starts at.
struct DtcParams {
  double V_dc = 0;     ///< DC-link voltage, V, > 0
  double T_s = 0;      ///< controller sample period, s, > 0
  double T_speed = 0;  ///< speed-loop period, s, an integer multiple of T_s
  double d_psi = 0;    ///< flux hysteresis half-band, Wb, > 0
  double d_T = 0;      ///< torque hysteresis half-band, N m, > 0
  double psi_ref = 0;  ///< stator-flux reference up to base speed, Wb, > 0
  double w_base = 0;   ///< base speed (mechanical), rad/s, > 0
  double Kp = 0;       ///< speed PI proportional gain, N m s/rad, >= 0
  double Ki = 0;       ///< speed PI integral gain, N m/rad, >= 0
  double T_max = 0;    ///< torque-reference limit, N m, > 0
  /// Speed-reference rate limit, rad/s^2, > 0.
  double ramp_max = 0;
  bool true_flux = false;  ///< use the machine's true stator flux, not the estimate

  /// Throws std::invalid_argument naming the parameter and its value when out of range.
  void validate() const;
  /// Number of controller samples per speed-loop sample, round(T_speed / T_s).
  int speedLoopDivider() const;
};

/// Inverter leg states, 1 = upper switch on (phase at +V_dc), 0 = lower switch on.
struct InverterSwitches {
  int S_a = 0;
  int S_b = 0;
  int S_c = 0;
};
bool operator==(const InverterSwitches& x, const InverterSwitches& y);
bool operator!=(const InverterSwitches& x, const InverterSwitches& y);

/// Voltage vector V_n: n = 1..6 are V1 = 100, V2 = 110, V3 = 010, V4 = 011, V5 = 001,
/// V6 = 101 (S_a S_b S_c); any other n wraps modulo 6 into 1..6 (so V0 is not reachable here).
InverterSwitches activeVector(int n);
/// The zero vectors V0 = 000 and V7 = 111.
InverterSwitches zeroVector0();
InverterSwitches zeroVector7();
/// Number of legs that differ between two switch states, 0..3.
int countSwitchChanges(const InverterSwitches& from, const InverterSwitches& to);

/// Inverter output space vector v_s = (2/3) V_dc (S_a + S_b e^{j 2pi/3} + S_c e^{j 4pi/3}), V.
AlphaBeta calcInverterVoltage(double V_dc, const InverterSwitches& s);

/// Sector 1..6 of the angle of psi; sector k spans [(k-1) 60 - 30, (k-1) 60 + 30) degrees.
/// A zero vector lies in sector 1.
int calcSector(const AlphaBeta& psi);

/// Two-level flux comparator: +1 (raise |psi|) once e_psi > d_psi, -1 (lower) once
/// e_psi < -d_psi, otherwise the previous output. e_psi = psi_ref - |psi|, Wb.
int updateFluxComparator(double e_psi, double d_psi, int previous);

/// Three-level torque comparator on e_T = T_ref - T_est (N m), output +1 (raise torque),
/// 0 (hold), -1 (lower torque):
///   from 0: +1 once e_T > d_T, -1 once e_T < -d_T;
///   from +1: back to 0 once e_T <= 0;   from -1: back to 0 once e_T >= 0.
/// Inside the band the output changes only where the error crosses zero from an active state:
/// no chatter.
int updateTorqueComparator(double e_T, double d_T, int previous);

/// Takahashi switching table for sector k (1..6) and comparator outputs:
///   flux +1, torque +1 -> V(k+1);  flux -1, torque +1 -> V(k+2);
///   flux +1, torque -1 -> V(k-1);  flux -1, torque -1 -> V(k-2);
///   torque 0 -> V0 or V7, whichever needs fewer switch changes from `held` (V0 on a tie).
InverterSwitches selectSwitches(int sector, int flux_cmd, int torque_cmd,
                                const InverterSwitches& held);

/// Flux reference with field weakening: psi_ref for |w_m| <= w_base, psi_ref w_base / |w_m|
/// above, Wb.
double calcFluxReference(double psi_ref, double w_base, double w_m);

/// Moves `current` toward `target` by at most max_step (>= 0).
double applyRateLimit(double current, double target, double max_step);

/// One speed-PI sample (period T_speed): returns T_ref (N m) and updates the integral
/// `integral` (N m) with conditional-integration anti-windup.
double stepSpeedPi(const DtcParams& d, double& integral, double w_ref, double w_m);

/// What the controller measures at a sample.
struct DtcMeasurement {
  AlphaBeta i_s;         ///< stator current, A
  double w_m = 0;        ///< rotor speed, rad/s
  AlphaBeta psi_s_true;  ///< the machine's stator flux, Wb (used only when true_flux)
};

/// Everything the controller remembers between samples.
struct DtcState {
  AlphaBeta psi_est;                  ///< estimated stator flux, Wb
  InverterSwitches switches;          ///< held switch states
  int flux_cmd = 1;                   ///< flux comparator output, +1 or -1
  int torque_cmd = 0;                 ///< torque comparator output, +1, 0 or -1
  int sector = 1;                     ///< sector of the flux used, 1..6
  double psi_mag = 0;                 ///< magnitude of the flux used, Wb
  double psi_target = 0;              ///< flux reference after field weakening, Wb
  double T_est = 0;                   ///< torque estimate, N m
  double T_ref = 0;                   ///< torque reference, N m
  bool torque_mode = false;           ///< true: T_ref = T_command, the speed loop is off
  double T_command = 0;               ///< torque command in torque mode, N m
  double w_target = 0;                ///< speed reference as set, rad/s
  double w_ramped = 0;                ///< rate-limited speed reference the PI sees, rad/s
  double pi_integral = 0;             ///< speed-PI integral part, N m
  double w_s_est = 0;                 ///< estimated stator angular frequency (filtered), rad/s
  double last_angle = 0;              ///< flux angle at the previous sample, rad
  long samples = 0;                   ///< samples taken since the start
  long counted_samples = 0;           ///< samples since the switching counters were reset
  std::array<long, 3> transitions{};  ///< switch transitions per leg since the reset
};

/// Time constant of the first-order filter on the stator-frequency estimate, s.
constexpr double kStatorFrequencyFilterTau = 2e-3;

/// Takes one controller sample (steps 1-6 above), updating `st` in place.
/// R_s, p: the machine data the controller knows.
void stepDtc(const DtcParams& d, double R_s, int p, const DtcMeasurement& meas, DtcState& st);

/// Mean switching frequency of leg 0..2 since the counter reset, transitions / 2 / elapsed, Hz.
double calcLegSwitchingFrequency(const DtcParams& d, const DtcState& st, int leg);

}  // namespace shearer
