// The run loop: a fixed-step explicit integrator over the Simbody system, with Simbody's
// scheduled and triggered events and reporters, progress, and guards that stop a run cleanly.
#pragma once

#include <Simbody.h>

#include <functional>
#include <string>

#include "forces/dtc_controller.h"
#include "sim/run_monitor.h"
#include "system/operator_rhs.h"

namespace shearer {

/// Integrator choice. Fixed step: the 20 us DTC sample caps the step anyway, and a fixed
/// step converges as the step is halved (tests check it).
///
/// Default: classic "rk4" at 20 us, one step per DTC sample (the scenarios' 25 kHz output
/// rows fall on every second step end), with the steps ending at the mesh-stiffness switches
/// (system/mesh_switch_stops.h). Why, with the measurements: bench/README.md, "The
/// integrator settings, and why"; tests/sim/test_integrator_convergence.cpp checks that the
/// default converges as the step is halved.
///
/// Methods of the fixed-step loop in simulation.cpp, each over Simbody's realize() of the
/// whole system (force evaluations per step):
///   "rk3"  Runge-Kutta 3 (Butcher's 3(2), Simbody's RungeKutta3 tableau), 3 evaluations;
///   "rk4"  the classic Runge-Kutta 4, 4 evaluations (no Simbody counterpart);
///   "rkm"  Runge-Kutta-Merson 4, 5 evaluations;
///   "rk2"  explicit trapezoid (Heun), 2 evaluations;
///   "se"   semi-explicit Euler (u and z explicit, then q from the new u), 1 evaluation.
/// A step ends at every scheduled event and report time; times that differ by round-off
/// only are taken as one instant, and a scheduled time within 5 % short of or 0.1 % beyond
/// a full step ends that step instead of leaving a sliver (Simbody's rule).
/// "simbody-rk3", "simbody-rkm", "simbody-rk2", "simbody-se": the same methods run by
/// Simbody's own TimeStepper and Integrator objects (RungeKutta3, RungeKuttaMerson,
/// RungeKutta2, SemiExplicitEuler), reports interpolated inside a step: the reference the
/// benchmark measures the loop against.
struct IntegratorSettings {
  std::string method = "rk4";       ///< see above
  double step = kDefaultDtcPeriod;  ///< fixed step, s, > 0 (one per default DTC sample)
  /// The fixed-step loop evaluates the stage derivatives with this operator-form right-hand
  /// side (system/operator_rhs.h) instead of realize(Acceleration); null: realize. Steps
  /// that start where a triggered event is watched still realize Acceleration (its
  /// witnesses need it), and so do reports and event handlers.
  const OperatorRhs* rhs = nullptr;
};

/// How a run ended.
struct RunResult {
  double t_end = 0;        ///< simulated time reached, s
  bool completed = false;  ///< reached the requested end time
  std::string ended_by;    ///< "completed", "interrupted", "guard: ..."
  double wall_s = 0;       ///< wall-clock time, s
  long steps = 0;          ///< integrator steps taken
  long realizations = 0;   ///< force evaluations (Dynamics realizations)
};

/// Callbacks of one run. Each is optional.
struct RunHooks {
  double output_period = 0;                         ///< s; 0: no output
  std::function<void(const SimTK::State&)> output;  ///< called at t = 0 and every period
  bool progress = true;                             ///< progress lines on stderr
  /// Period of the samples, s: `sample` and `guard` run at t = 0 and every sample period,
  /// however often rows are written. 0: the integrator step (IntegratorSettings::step). A
  /// run of a DTC drive gives the controller's period T_s, so the samples fall on the
  /// controller's own instants and see what it saw.
  double sample_period = 0;
  /// Called at every sample with the state realized to Velocity: the monitors and figures
  /// that must not depend on the output rate (src/sim/run.h).
  std::function<void(const SimTK::State&)> sample;
  /// Checked at every sample (after `sample`); a non-empty return stops the run with that
  /// reason.
  std::function<std::string(const SimTK::State&)> guard;
};

/// Two times closer than this fraction of the step are one instant (the round-off of
/// k * period against a sum of steps): where simulate() takes the requested end as reached.
constexpr double kSameInstantRel = 1e-6;

/// Advances `state` to t_end through `monitor` (part of the system since it was built).
/// The last step ends exactly at t_end: a t_end that is not a whole number of steps gets a
/// shorter last step (the controller keeps its own sampling grid, k T_s, throughout).
/// Stops early on SIGINT/SIGTERM or a guard, keeping the state reached; a run that stops
/// between output instants calls hooks.output once more with that state, so the last row is
/// at the stop time. The state handed
/// to reporters (and so to the hooks) is realized through Velocity; scheduled reports at an
/// instant see the state before that instant's events, as with Simbody's TimeStepper.
/// Triggered events are handled at the end of the step in which their witness changed sign.
RunResult simulate(SimTK::MultibodySystem& system, RunMonitor& monitor, SimTK::State& state,
                   double t_end, const IntegratorSettings& settings, const RunHooks& hooks);

/// Installs SIGINT/SIGTERM handlers that ask a running simulate() to stop.
void installStopSignalHandlers();
/// True once a stop signal arrived.
bool stopRequested();
/// Forgets a stop signal that arrived, so a process that runs several times (the Python
/// module) starts its next run afresh.
void clearStopRequest();

}  // namespace shearer
