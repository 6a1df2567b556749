// The run loop: a Simbody TimeStepper with a fixed-step Runge-Kutta integrator, reporters
// at the output rate, progress, and guards that stop a run cleanly.
#pragma once

#include <Simbody.h>

#include <functional>
#include <string>

#include "system/run_monitor.h"

namespace shearer {

/// Integrator choice. Fixed step: the DTC and the mesh-stiffness switches cap the step
/// anyway, and a fixed step converges as the step is halved (tests check it).
struct IntegratorSettings {
  std::string method = "rk3";  ///< "rk3" (RungeKutta3), "rkm" (RK-Merson), "rk2"
  double step = 1e-5;          ///< fixed step, s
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
  /// Checked at the output period; a non-empty return stops the run with that reason.
  std::function<std::string(const SimTK::State&)> guard;
};

/// Advances `state` to t_end through `monitor` (part of the system since it was built).
/// Stops early on SIGINT/SIGTERM or a guard, keeping the state reached.
RunResult simulate(SimTK::MultibodySystem& system, RunMonitor& monitor, SimTK::State& state,
                   double t_end, const IntegratorSettings& settings, const RunHooks& hooks);

/// Installs SIGINT/SIGTERM handlers that ask a running simulate() to stop.
void installStopSignalHandlers();
/// True once a stop signal arrived.
bool stopRequested();

}  // namespace shearer
