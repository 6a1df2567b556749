// Runtime guards: cheap checks of a running drive train, made at every controller sample
// (every T_s of a DTC drive, every step otherwise; src/sim/run.h), whatever the output rate,
// that stop a run whose numbers can no longer be trusted. Each check is a plain function over the
// train and a State and returns "" when all is well, else a one-line diagnosis that names the
// quantity, its value, the limit and the simulated time.
#pragma once

#include <Simbody.h>

#include <string>

#include "system/drive_train.h"

namespace shearer {

/// Limits of the runtime guards, SI units. The defaults and their reasons are in
/// defaultGuardLimits().
struct GuardLimits {
  /// Motor speed magnitude above which the run stops, rad/s (> 0). 0: the default rule of
  /// defaultOverspeed(), re-evaluated at each check against the present speed reference.
  double overspeed = 0;
  /// Stator flux collapse: |psi_s| below this fraction of the flux reference, - (in (0, 1)).
  double flux_low = 0.5;
  /// Stator flux runaway: |psi_s| above this fraction of the flux reference, - (> 1).
  double flux_high = 1.5;
  /// Largest elastic mesh deflection, as a fraction of the module, - (> 0).
  double mesh_deflection = 0.1;
  /// Shortest gap of the run thread's CPU time between two readings of the progress
  /// watchdog (every RunGuards::kWatchdogEvery-th check) that counts as a stall, s (> 0).
  double stall_cpu_min = 60;
  /// A gap longer than this many times the mean gap so far also counts, - (> 1).
  double stall_factor = 100;
};

/// The limits every scenario uses unless a flag overrides them.
GuardLimits defaultGuardLimits();

/// Overspeed factor on the operating (or reference) speed: 1.3. A drive in speed control
/// holds the motor close to its reference: in the scenario smoke tests and the scheme tests
/// the motor speed stays within 1 % above the highest reference. 30 % above means the
/// control is lost (a broken load, a runaway loop) or the integration has diverged.
constexpr double kOverspeedFactor = 1.3;

/// The default overspeed limit at state `s`, rad/s: kOverspeedFactor times the larger of the
/// model's operating motor speed and the present speed-reference magnitude (so a scheme
/// that raises the speed on purpose does not trip it).
double defaultOverspeed(const DriveTrain& train, const SimTK::State& s);

/// Every continuous state (q, u, z) and the time finite. Needs no realization.
std::string checkFiniteState(const SimTK::State& s);

/// |w_m| <= limit (rad/s). State realized to Velocity.
std::string checkOverspeed(const DriveTrain& train, const SimTK::State& s, double limit);

/// Flux reference of the induction machine at state `s`, Wb, the value |psi_s| should
/// hold: the DTC's reference with field weakening at the measured speed, or on the grid the
/// winding voltage peak over the supply's angular frequency (0 with the ideal drive, or on
/// the grid before switch-on).
double fluxReference(const DriveTrain& train, const SimTK::State& s);

/// Start-up time of the induction machine, s: until then the flux guard is off unless the
/// machine started magnetised. The switch-on time (0 for the inverter) plus five stator
/// transient time constants sigma L_s / R_s, after which the DC offset of a direct-on-line
/// switch-on (|psi_s| swinging between 0 and twice the reference) has decayed below 1 %,
/// and at least 20 ms (one grid period at 50 Hz; the DTC magnetises the machine in a few ms).
/// 0 with the ideal drive.
double fluxStartupTime(const DriveTrain& train);

/// flux_low <= |psi_s| / fluxReference <= flux_high (no check with the ideal drive or a
/// zero reference). State realized to Model.
std::string checkStatorFlux(const DriveTrain& train, const SimTK::State& s, double flux_low,
                            double flux_high);

/// For every mesh (sun-planet, ring-planet, explicit stages): the elastic deflection
/// |delta| - b/2 (b: backlash) at most `fraction` times the module, the module taken from the
/// mesh's own geometry, m = 2 r_b1 / (z_1 cos alpha). State realized to Position.
std::string checkMeshDeflection(const DriveTrain& train, const SimTK::State& s, double fraction);

/// Watches the CPU time between successive checks (a wall-clock watchdog that does not count
/// time the process was suspended, by Ctrl-Z or a busy machine). The integrator stalls when
/// one check interval takes longer than max(stall_cpu_min, stall_factor x mean gap so far): a
/// step size collapsing by orders of magnitude, or an event loop that repeats without
/// advancing time. Only a stall that ends can be seen from here; a hang inside one step
/// never reaches the next check.
class ProgressWatchdog {
 public:
  ProgressWatchdog(double stall_cpu_min, double stall_factor);
  /// Records a check at simulated time t_sim (s) and CPU time cpu (s, any origin); returns
  /// the diagnosis when the gap since the previous check is a stall.
  std::string check(double t_sim, double cpu);

 private:
  double min_, factor_;
  long gaps_ = 0;
  double sum_ = 0;
  double last_sim_ = 0, last_cpu_ = 0;
  bool started_ = false;
};

/// All the guards of one run, in order: finite state, overspeed, stator flux (armed after
/// start-up), mesh deflection, progress (the calling thread's CPU time, at every
/// kWatchdogEvery-th check). The first diagnosis is kept: check() returns it from then on, so
/// the reason names the first instant the run went wrong.
class RunGuards {
 public:
  /// The progress watchdog reads the CPU clock at the first check and then at every this
  /// many: 1 ms of simulated time at T_s = 20 us, against the 60 s a stall takes by default.
  static constexpr long kWatchdogEvery = 50;
  RunGuards(const DriveTrain& train, const GuardLimits& limits);
  /// Runs the checks at state `s` (realized to Velocity at least); "" while all is well.
  std::string check(const SimTK::State& s);
  /// The first diagnosis, "" if none.
  const std::string& reason() const { return reason_; }

 private:
  const DriveTrain& train_;
  GuardLimits limits_;
  double flux_armed_at_;
  bool flux_armed_ = false;
  bool first_ = true;
  long checks_ = 0;  ///< checks made so far
  ProgressWatchdog watchdog_;
  std::string reason_;
};

}  // namespace shearer
