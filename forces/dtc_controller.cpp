#include "forces/dtc_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "forces/constants.h"
#include "forces/param_checks.h"

namespace shearer {

namespace {

constexpr const char* kOwner = "DTC";

// Wraps an angle difference into (-pi, pi].
double wrapAngle(double a) {
  while (a > kPi) a -= kTwoPi;
  while (a <= -kPi) a += kTwoPi;
  return a;
}

}  // namespace

void DtcParams::validate() const {
  checks::requirePositive(kOwner, "DC-link voltage V_dc", "V", V_dc);
  checks::requirePositive(kOwner, "sample period T_s", "s", T_s);
  checks::requirePositive(kOwner, "speed-loop period T_speed", "s", T_speed);
  if (T_speed < T_s)
    checks::reject(kOwner,
                   "speed-loop period T_speed must be >= T_s = " + checks::formatValue(T_s) + " s",
                   T_speed);
  const double n = T_speed / T_s;
  if (std::abs(n - std::round(n)) > 1e-6 * n)
    checks::reject(kOwner,
                   "speed-loop period T_speed must be an integer multiple of T_s = " +
                       checks::formatValue(T_s) + " s",
                   T_speed);
  checks::requirePositive(kOwner, "flux band d_psi", "Wb", d_psi);
  checks::requirePositive(kOwner, "torque band d_T", "N m", d_T);
  checks::requirePositive(kOwner, "flux reference psi_ref", "Wb", psi_ref);
  checks::requirePositive(kOwner, "base speed w_base", "rad/s", w_base);
  checks::requireNonNegative(kOwner, "speed PI gain Kp", "N m s/rad", Kp);
  checks::requireNonNegative(kOwner, "speed PI gain Ki", "N m/rad", Ki);
  checks::requirePositive(kOwner, "torque limit T_max", "N m", T_max);
  checks::requirePositive(kOwner, "speed-reference rate limit ramp_max", "rad/s^2", ramp_max);
}

int DtcParams::speedLoopDivider() const {
  return std::max(1, static_cast<int>(std::lround(T_speed / T_s)));
}

bool operator==(const InverterSwitches& x, const InverterSwitches& y) {
  return x.S_a == y.S_a && x.S_b == y.S_b && x.S_c == y.S_c;
}
bool operator!=(const InverterSwitches& x, const InverterSwitches& y) {
  return !(x == y);
}

InverterSwitches activeVector(int n) {
  static const InverterSwitches kTable[6] = {{1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                             {0, 1, 1}, {0, 0, 1}, {1, 0, 1}};
  const int k = ((n - 1) % 6 + 6) % 6;
  return kTable[k];
}

InverterSwitches zeroVector0() {
  return {0, 0, 0};
}
InverterSwitches zeroVector7() {
  return {1, 1, 1};
}

int countSwitchChanges(const InverterSwitches& from, const InverterSwitches& to) {
  return (from.S_a != to.S_a) + (from.S_b != to.S_b) + (from.S_c != to.S_c);
}

AlphaBeta calcInverterVoltage(double V_dc, const InverterSwitches& s) {
  // e^{j 2pi/3} = -1/2 + j sqrt(3)/2, e^{j 4pi/3} = -1/2 - j sqrt(3)/2.
  const double k = 2.0 / 3.0 * V_dc;
  const double h = 0.5 * std::sqrt(3.0);
  return {k * (s.S_a - 0.5 * s.S_b - 0.5 * s.S_c), k * h * (s.S_b - s.S_c)};
}

int calcSector(const AlphaBeta& psi) {
  double deg = std::atan2(psi.beta, psi.alpha) * 180.0 / kPi;  // (-180, 180]
  deg += 30.0;
  if (deg < 0) deg += 360.0;
  const int k = static_cast<int>(std::floor(deg / 60.0));
  return k % 6 + 1;
}

int updateFluxComparator(double e_psi, double d_psi, int previous) {
  if (e_psi > d_psi) return 1;
  if (e_psi < -d_psi) return -1;
  return previous >= 0 ? 1 : -1;
}

int updateTorqueComparator(double e_T, double d_T, int previous) {
  if (previous > 0) return e_T <= 0 ? (e_T < -d_T ? -1 : 0) : 1;
  if (previous < 0) return e_T >= 0 ? (e_T > d_T ? 1 : 0) : -1;
  if (e_T > d_T) return 1;
  if (e_T < -d_T) return -1;
  return 0;
}

InverterSwitches selectSwitches(int sector, int flux_cmd, int torque_cmd,
                                const InverterSwitches& held) {
  if (torque_cmd == 0) {
    const InverterSwitches v0 = zeroVector0(), v7 = zeroVector7();
    return countSwitchChanges(held, v7) < countSwitchChanges(held, v0) ? v7 : v0;
  }
  const bool up = flux_cmd > 0;
  if (torque_cmd > 0) return activeVector(sector + (up ? 1 : 2));
  return activeVector(sector - (up ? 1 : 2));
}

double calcFluxReference(double psi_ref, double w_base, double w_m) {
  const double w = std::abs(w_m);
  return w > w_base ? psi_ref * w_base / w : psi_ref;
}

double applyRateLimit(double current, double target, double max_step) {
  return current + std::clamp(target - current, -max_step, max_step);
}

double stepSpeedPi(const DtcParams& d, double& integral, double w_ref, double w_m) {
  const double e = w_ref - w_m;
  const double unsat = d.Kp * e + integral;
  const bool saturated_up = unsat > d.T_max && e > 0;
  const bool saturated_down = unsat < -d.T_max && e < 0;
  if (!saturated_up && !saturated_down)
    integral = std::clamp(integral + d.Ki * e * d.T_speed, -d.T_max, d.T_max);
  return std::clamp(d.Kp * e + integral, -d.T_max, d.T_max);
}

void stepDtc(const DtcParams& d, double R_s, int p, const DtcMeasurement& meas, DtcState& st) {
  const bool first = st.samples == 0;
  // 1. Speed loop at its own period, on the rate-limited reference.
  if (st.samples % d.speedLoopDivider() == 0) {
    st.w_ramped = applyRateLimit(st.w_ramped, st.w_target, d.ramp_max * d.T_speed);
    if (st.torque_mode)
      st.T_ref = std::clamp(st.T_command, -d.T_max, d.T_max);
    else
      st.T_ref = stepSpeedPi(d, st.pi_integral, st.w_ramped, meas.w_m);
  }
  // 2. Flux: the estimator integrates the voltage held since the previous sample.
  if (!first) {
    const AlphaBeta v = calcInverterVoltage(d.V_dc, st.switches);
    st.psi_est.alpha += (v.alpha - R_s * meas.i_s.alpha) * d.T_s;
    st.psi_est.beta += (v.beta - R_s * meas.i_s.beta) * d.T_s;
  }
  const AlphaBeta psi = d.true_flux ? meas.psi_s_true : st.psi_est;
  // 3. Torque, flux magnitude, sector, stator frequency.
  st.T_est = 1.5 * p * (psi.alpha * meas.i_s.beta - psi.beta * meas.i_s.alpha);
  st.psi_mag = magnitude(psi);
  st.sector = calcSector(psi);
  const double angle = std::atan2(psi.beta, psi.alpha);
  if (!first) {
    const double w_raw = wrapAngle(angle - st.last_angle) / d.T_s;
    st.w_s_est += (1.0 - std::exp(-d.T_s / kStatorFrequencyFilterTau)) * (w_raw - st.w_s_est);
  }
  st.last_angle = angle;
  // 4-5. References, comparators, table.
  st.psi_target = calcFluxReference(d.psi_ref, d.w_base, meas.w_m);
  st.flux_cmd = updateFluxComparator(st.psi_target - st.psi_mag, d.d_psi, st.flux_cmd);
  st.torque_cmd = updateTorqueComparator(st.T_ref - st.T_est, d.d_T, st.torque_cmd);
  const InverterSwitches next = selectSwitches(st.sector, st.flux_cmd, st.torque_cmd, st.switches);
  st.transitions[0] += next.S_a != st.switches.S_a;
  st.transitions[1] += next.S_b != st.switches.S_b;
  st.transitions[2] += next.S_c != st.switches.S_c;
  st.switches = next;
  ++st.samples;
  ++st.counted_samples;
}

double calcLegSwitchingFrequency(const DtcParams& d, const DtcState& st, int leg) {
  if (leg < 0 || leg > 2)
    throw std::invalid_argument("DTC: leg must be 0, 1 or 2, got " + std::to_string(leg));
  if (st.counted_samples == 0) return 0.0;
  return st.transitions[leg] / 2.0 / (st.counted_samples * d.T_s);
}

}  // namespace shearer
