#include "sim/simulation.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace shearer {
namespace {

std::atomic<bool> g_stop{false};

void onSignal(int) {
  g_stop = true;
}

using Clock = std::chrono::steady_clock;

std::unique_ptr<SimTK::Integrator> makeIntegrator(const SimTK::MultibodySystem& system,
                                                  const IntegratorSettings& s) {
  std::unique_ptr<SimTK::Integrator> integ;
  if (s.method == "rk3")
    integ = std::make_unique<SimTK::RungeKutta3Integrator>(system);
  else if (s.method == "rkm")
    integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
  else if (s.method == "rk2")
    integ = std::make_unique<SimTK::RungeKutta2Integrator>(system);
  else
    throw std::invalid_argument("unknown integrator '" + s.method + "' (rk3, rkm, rk2)");
  if (!(s.step > 0)) throw std::invalid_argument("integrator step must be > 0 s");
  integ->setFixedStepSize(s.step);
  return integ;
}

/// One progress line per second of wall time: on a terminal rewritten in place.
class Progress {
 public:
  Progress(double t_end, Clock::time_point start) : t_end_(t_end), start_(start), last_(start) {}
  void update(double t) {
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_).count() < 1.0) return;
    last_ = now;
    shown_ = true;
    const double wall = std::chrono::duration<double>(now - start_).count();
    const double ratio = t > 0 ? wall / t : 0;
    std::fprintf(stderr, "%st = %.3f / %.3f s  (%.2f s wall per s simulated, %.0f s left)%s",
                 tty_ ? "\r" : "", t, t_end_, ratio, ratio * (t_end_ - t), tty_ ? "" : "\n");
    std::fflush(stderr);
  }
  ~Progress() {
    if (tty_ && shown_) std::fputc('\n', stderr);
  }

 private:
  double t_end_;
  Clock::time_point start_, last_;
  bool tty_ = isatty(2) != 0;
  bool shown_ = false;
};

}  // namespace

void installStopSignalHandlers() {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
}

bool stopRequested() {
  return g_stop;
}

RunResult simulate(SimTK::MultibodySystem& system, RunMonitor& monitor, SimTK::State& state,
                   double t_end, const IntegratorSettings& settings, const RunHooks& hooks) {
  RunResult result;
  std::string reason;
  const auto start = Clock::now();
  Progress progress(t_end, start);
  // Guards and stop requests are checked at the output period, or every 1 ms without output.
  monitor.setPeriod(hooks.output_period > 0 ? hooks.output_period : 1e-3);
  double last_output = -1;
  auto output = [&](const SimTK::State& s) {
    if (!hooks.output || s.getTime() <= last_output) return;  // one row per instant
    last_output = s.getTime();
    hooks.output(s);
  };
  monitor.setCallback([&](const SimTK::State& s) {
    if (hooks.output_period > 0) output(s);
    if (hooks.progress) progress.update(s.getTime());
    if (hooks.guard) {
      std::string why = hooks.guard(s);
      if (!why.empty()) {
        reason = "guard: " + why;
        return true;
      }
    }
    if (g_stop) {
      reason = "interrupted";
      return true;
    }
    return false;
  });
  auto integ = makeIntegrator(system, settings);
  SimTK::TimeStepper ts(system, *integ);
  ts.initialize(state);
  if (hooks.output) {
    system.realize(ts.getState(), SimTK::Stage::Acceleration);
    output(ts.getState());
  }
  // Advance in chunks so a stop request (guard, signal) ends the run within one chunk.
  constexpr double kChunk = 0.01;  // s of simulated time
  while (!monitor.stopRequested() && !g_stop) {
    const double t = ts.getState().getTime();
    if (t >= t_end - 0.5 * settings.step) break;
    const auto status = ts.stepTo(std::min(t_end, t + kChunk));
    if (status == SimTK::Integrator::EndOfSimulation) break;
  }
  monitor.setCallback({});
  state = ts.getState();
  result.t_end = state.getTime();
  result.completed = reason.empty() && !g_stop && result.t_end >= t_end - 0.5 * settings.step;
  result.ended_by = result.completed ? "completed" : (reason.empty() ? "interrupted" : reason);
  result.steps = integ->getNumStepsTaken();
  result.realizations = integ->getNumRealizations();
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace shearer
