#include "forces/induction_machine.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "forces/constants.h"
#include "forces/param_checks.h"

namespace shearer {

namespace {

using Complex = std::complex<double>;

constexpr const char* kOwner = "induction machine";

AlphaBeta toAlphaBeta(const Complex& x) {
  return {x.real(), x.imag()};
}

// Torque of the constant-stator-flux steady state at slip frequency w_sl (rad/s), with the
// stator flux real and equal to psi_s_mag. Fills i_s and i_r.
double torqueAtSlipFrequency(const InductionMachineParams& m, double psi_s_mag, double w_sl,
                             Complex& i_s, Complex& i_r) {
  // Rotor, synchronous frame: 0 = R_r i_r + j w_sl (L_m i_s + L_r i_r)  =>  i_r = k i_s.
  const Complex j(0, 1);
  const Complex k = -j * w_sl * m.L_m / (m.R_r + j * w_sl * m.L_r());
  i_s = psi_s_mag / (m.L_s() + m.L_m * k);
  i_r = k * i_s;
  return 1.5 * m.p * psi_s_mag * i_s.imag();
}

}  // namespace

double magnitude(const AlphaBeta& x) {
  return std::hypot(x.alpha, x.beta);
}

void InductionMachineParams::validate() const {
  checks::requirePositive(kOwner, "stator resistance R_s", "ohm", R_s);
  checks::requirePositive(kOwner, "rotor resistance R_r", "ohm", R_r);
  checks::requirePositive(kOwner, "stator leakage inductance L_ls", "H", L_ls);
  checks::requirePositive(kOwner, "rotor leakage inductance L_lr", "H", L_lr);
  checks::requirePositive(kOwner, "magnetizing inductance L_m", "H", L_m);
  if (p < 1)
    throw std::invalid_argument("induction machine: pole pairs p must be >= 1, got " +
                                std::to_string(p));
}

MachineCurrents calcCurrents(const InductionMachineParams& m, const MachineFluxes& psi) {
  const double L_s = m.L_s(), L_r = m.L_r();
  const double inv_det = 1.0 / (L_s * L_r - m.L_m * m.L_m);
  MachineCurrents i;
  i.i_s.alpha = (L_r * psi.psi_s.alpha - m.L_m * psi.psi_r.alpha) * inv_det;
  i.i_s.beta = (L_r * psi.psi_s.beta - m.L_m * psi.psi_r.beta) * inv_det;
  i.i_r.alpha = (L_s * psi.psi_r.alpha - m.L_m * psi.psi_s.alpha) * inv_det;
  i.i_r.beta = (L_s * psi.psi_r.beta - m.L_m * psi.psi_s.beta) * inv_det;
  return i;
}

MachineFluxes calcFluxDerivatives(const InductionMachineParams& m, const MachineFluxes& psi,
                                  const MachineCurrents& i, const AlphaBeta& v_s, double w_m) {
  const double w_r = m.p * w_m;  // electrical rotor speed, rad/s
  MachineFluxes d;
  d.psi_s.alpha = v_s.alpha - m.R_s * i.i_s.alpha;
  d.psi_s.beta = v_s.beta - m.R_s * i.i_s.beta;
  // j w_r psi_r = w_r (-psi_r_beta, psi_r_alpha)
  d.psi_r.alpha = -m.R_r * i.i_r.alpha - w_r * psi.psi_r.beta;
  d.psi_r.beta = -m.R_r * i.i_r.beta + w_r * psi.psi_r.alpha;
  return d;
}

double calcTorque(const InductionMachineParams& m, const AlphaBeta& psi_s, const AlphaBeta& i_s) {
  return 1.5 * m.p * (psi_s.alpha * i_s.beta - psi_s.beta * i_s.alpha);
}

double calcInputPower(const AlphaBeta& v_s, const AlphaBeta& i_s) {
  return 1.5 * (v_s.alpha * i_s.alpha + v_s.beta * i_s.beta);
}

double calcCopperLoss(const InductionMachineParams& m, const MachineCurrents& i) {
  const double is2 = i.i_s.alpha * i.i_s.alpha + i.i_s.beta * i.i_s.beta;
  const double ir2 = i.i_r.alpha * i.i_r.alpha + i.i_r.beta * i.i_r.beta;
  return 1.5 * (m.R_s * is2 + m.R_r * ir2);
}

double calcMagneticEnergy(const MachineFluxes& psi, const MachineCurrents& i) {
  return 0.75 * (psi.psi_s.alpha * i.i_s.alpha + psi.psi_s.beta * i.i_s.beta +
                 psi.psi_r.alpha * i.i_r.alpha + psi.psi_r.beta * i.i_r.beta);
}

PhaseValues toPhases(const AlphaBeta& x) {
  const double h = 0.5 * std::sqrt(3.0) * x.beta;
  return {x.alpha, -0.5 * x.alpha + h, -0.5 * x.alpha - h};
}

EquivalentCircuitPoint calcEquivalentCircuit(const InductionMachineParams& m, double V_ph_rms,
                                             double f_e, double slip) {
  m.validate();
  if (!(f_e > 0))
    throw std::invalid_argument("equivalent circuit: frequency f_e must be > 0 Hz, got " +
                                checks::formatValue(f_e));
  const Complex j(0, 1);
  const double w_e = kTwoPi * f_e;
  const Complex Z_m = j * w_e * m.L_m;
  // Rotor branch as an admittance, s / (R_r + j s X_lr), so that s = 0 is an open branch.
  const Complex Y_r = slip / (m.R_r + j * slip * w_e * m.L_lr);
  const Complex Z_par = 1.0 / (1.0 / Z_m + Y_r);
  const Complex Z = m.R_s + j * w_e * m.L_ls + Z_par;

  EquivalentCircuitPoint pt;
  pt.slip = slip;
  pt.w_m = (1.0 - slip) * w_e / m.p;
  pt.I_s = V_ph_rms / Z;
  const Complex E = pt.I_s * Z_par;  // air-gap voltage
  pt.I_r = E * Y_r;
  pt.I_s_rms = std::abs(pt.I_s);
  pt.I_r_rms = std::abs(pt.I_r);
  // Air-gap power 3 |I_r|^2 R_r / s = 3 |E|^2 s R_r / (R_r^2 + (s X_lr)^2), finite at s = 0.
  const double X_lr = w_e * m.L_lr;
  const double P_ag =
      3.0 * std::norm(E) * slip * m.R_r / (m.R_r * m.R_r + slip * slip * X_lr * X_lr);
  pt.T_e = P_ag / (w_e / m.p);
  pt.P_in = 3.0 * (V_ph_rms * std::conj(pt.I_s)).real();
  const double S = 3.0 * V_ph_rms * pt.I_s_rms;
  pt.power_factor = S > 0 ? pt.P_in / S : 0.0;
  return pt;
}

double solveSlipForTorque(const InductionMachineParams& m, double V_ph_rms, double f_e,
                          double T_e) {
  if (!(T_e >= 0) || !std::isfinite(T_e))
    throw std::invalid_argument("equivalent circuit: torque must be >= 0 N m, got " +
                                checks::formatValue(T_e));
  // Pull-out slip by golden-section search on (0, 1]; torque is unimodal in slip there.
  double a = 1e-9, b = 1.0;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 200; ++it) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (calcEquivalentCircuit(m, V_ph_rms, f_e, c).T_e >
        calcEquivalentCircuit(m, V_ph_rms, f_e, d).T_e)
      b = d;
    else
      a = c;
  }
  const double s_po = 0.5 * (a + b);
  const double T_po = calcEquivalentCircuit(m, V_ph_rms, f_e, s_po).T_e;
  if (T_e > T_po)
    throw std::invalid_argument("equivalent circuit: torque " + checks::formatValue(T_e) +
                                " N m exceeds the pull-out torque " + checks::formatValue(T_po) +
                                " N m");
  double lo = 0.0, hi = s_po;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (calcEquivalentCircuit(m, V_ph_rms, f_e, mid).T_e < T_e)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

MachineSteadyState calcSteadyStateAtFlux(const InductionMachineParams& m, double psi_s_mag,
                                         double T_e, double w_m) {
  m.validate();
  if (!(psi_s_mag > 0) || !std::isfinite(psi_s_mag))
    throw std::invalid_argument("steady state: stator flux must be > 0 Wb, got " +
                                checks::formatValue(psi_s_mag));
  // At constant stator flux the torque rises with slip frequency up to the pull-out value at
  // w_sl = R_r / (sigma L_r); solve |T_e| on that branch by bisection, then restore the sign.
  const double w_po = m.R_r / (m.sigma() * m.L_r());
  Complex i_s, i_r;
  const double T_po = torqueAtSlipFrequency(m, psi_s_mag, w_po, i_s, i_r);
  const double T_abs = std::abs(T_e);
  if (T_abs > T_po)
    throw std::invalid_argument("steady state: torque " + checks::formatValue(T_e) +
                                " N m exceeds the pull-out torque " + checks::formatValue(T_po) +
                                " N m at stator flux " + checks::formatValue(psi_s_mag) + " Wb");
  double lo = 0.0, hi = w_po;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (torqueAtSlipFrequency(m, psi_s_mag, mid, i_s, i_r) < T_abs)
      lo = mid;
    else
      hi = mid;
  }
  const double w_sl = (T_e < 0 ? -1.0 : 1.0) * 0.5 * (lo + hi);
  MachineSteadyState ss;
  ss.T_e = torqueAtSlipFrequency(m, psi_s_mag, w_sl, i_s, i_r);
  ss.w_e = m.p * w_m + w_sl;
  const Complex psi_s(psi_s_mag, 0.0);
  const Complex psi_r = m.L_m * i_s + m.L_r() * i_r;
  const Complex v = m.R_s * i_s + Complex(0, ss.w_e) * psi_s;
  ss.psi = {toAlphaBeta(psi_s), toAlphaBeta(psi_r)};
  ss.i = {toAlphaBeta(i_s), toAlphaBeta(i_r)};
  ss.v_s = toAlphaBeta(v);
  return ss;
}

MachineSteadyState calcSteadyStateAtVoltage(const InductionMachineParams& m, double v_peak,
                                            double w_e, double w_m, double voltage_angle) {
  m.validate();
  const Complex j(0, 1);
  const double w_sl = w_e - m.p * w_m;
  // Synchronous frame: [R_s + j w_e L_s, j w_e L_m; j w_sl L_m, R_r + j w_sl L_r] i = [v; 0].
  const Complex a11 = m.R_s + j * w_e * m.L_s(), a12 = j * w_e * m.L_m;
  const Complex a21 = j * w_sl * m.L_m, a22 = m.R_r + j * w_sl * m.L_r();
  const Complex v = std::polar(v_peak, voltage_angle);
  const Complex det = a11 * a22 - a12 * a21;
  const Complex i_s = v * a22 / det;
  const Complex i_r = -v * a21 / det;
  MachineSteadyState ss;
  ss.w_e = w_e;
  ss.i = {toAlphaBeta(i_s), toAlphaBeta(i_r)};
  ss.psi = {toAlphaBeta(m.L_s() * i_s + m.L_m * i_r), toAlphaBeta(m.L_m * i_s + m.L_r() * i_r)};
  ss.v_s = toAlphaBeta(v);
  ss.T_e = calcTorque(m, ss.psi.psi_s, ss.i.i_s);
  return ss;
}

}  // namespace shearer
