#include "sim/simulation.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

namespace shearer {
namespace {

std::atomic<bool> g_stop{false};

void onSignal(int) {
  g_stop = true;
}

using Clock = std::chrono::steady_clock;

/// Accuracy handed to event handlers: the default of Simbody's integrators.
constexpr double kEventAccuracy = 1e-3;
/// Scheduled times closer than this fraction of the step to the present time are taken as
/// now. They differ by the round-off of each handler's k * period (an ulp or a few): Simbody's
/// TimeStepper takes a step that short, at the price of a whole step's evaluations.
constexpr double kSimultaneousRel = kSameInstantRel;
/// A step may end this much beyond a full step, or this much short of it, at a scheduled
/// time instead of leaving a sliver for the next step (Simbody's AbstractIntegratorRep).
constexpr double kStretchRel = 1.001;
constexpr double kShrinkRel = 0.95;
/// Without output and samples, stop requests and progress are checked this often, s.
constexpr double kIdleCheckPeriod = 1e-3;

enum class Method { Rk3, Rk4, Rkm, Rk2, SemiExplicitEuler };

/// Prefix of the method names run by Simbody's TimeStepper.
const std::string kSimbodyPrefix = "simbody-";

/// The method of a name, with or without kSimbodyPrefix.
Method parseMethod(const std::string& name) {
  const bool simbody = name.compare(0, kSimbodyPrefix.size(), kSimbodyPrefix) == 0;
  const std::string m = simbody ? name.substr(kSimbodyPrefix.size()) : name;
  if (m == "rk3") return Method::Rk3;
  if (m == "rk4" && !simbody) return Method::Rk4;
  if (m == "rkm") return Method::Rkm;
  if (m == "rk2") return Method::Rk2;
  if (m == "se") return Method::SemiExplicitEuler;
  throw std::invalid_argument("unknown integrator '" + name +
                              "' (rk3, rk4, rkm, rk2, se, or rk3, rkm, rk2, se after simbody-)");
}

bool usesSimbodyStepper(const std::string& name) {
  return name.compare(0, kSimbodyPrefix.size(), kSimbodyPrefix) == 0;
}

std::unique_ptr<SimTK::Integrator> makeIntegrator(const SimTK::MultibodySystem& system,
                                                  Method method, double step) {
  std::unique_ptr<SimTK::Integrator> integ;
  switch (method) {
    case Method::Rk3:
      integ = std::make_unique<SimTK::RungeKutta3Integrator>(system);
      break;
    case Method::Rk4:  // parseMethod() lets no simbody-rk4 through: Simbody has none
    case Method::Rkm:
      integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
      break;
    case Method::Rk2:
      integ = std::make_unique<SimTK::RungeKutta2Integrator>(system);
      break;
    case Method::SemiExplicitEuler:
      integ = std::make_unique<SimTK::SemiExplicitEulerIntegrator>(system, step);
      break;
  }
  integ->setFixedStepSize(step);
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

/// The fixed-step loop: explicit Runge-Kutta stages written over the state's Y and YDot,
/// each evaluation one system.realize() to Acceleration, and the scheduled events, reports
/// and event triggers dispatched to the system's handlers between steps, as Simbody's
/// TimeStepper does, without its per-step overhead: no error norm, no Vector temporaries,
/// no interpolated State copy at reports, no sliver steps between events whose times
/// differ by round-off. The state is advanced in place.
class FixedStepLoop {
 public:
  FixedStepLoop(const SimTK::MultibodySystem& system, SimTK::State& s, Method method, double h,
                const OperatorRhs* rhs)
      : sys_(system), s_(s), method_(method), h_(h), tol_(kSimultaneousRel * h), rhs_(rhs) {
    sys_.realize(s_, SimTK::Stage::Instance);
    ny_ = s_.getNY();
    nq_ = s_.getNQ();
    nu_ = s_.getNU();
    for (auto* v : {&y0_, &f0_, &f1_, &f2_, &f3_, &ysave_, &fop_}) v->assign(ny_, 0.0);
    qdot_.resize(nq_);
    u_.resize(nu_);
    sys_.calcEventTriggerInfo(s_, trigger_info_);
  }

  /// Runs until t_end (the reports due then included, its events not) or until `stop`
  /// returns true, checked after every report and step. Returns false when a handler
  /// asked to terminate. At one instant, reports come before events, as in Simbody's
  /// TimeStepper; a scheduled time within round-off ahead moves the time there without a
  /// step, and the loop goes on from that instant.
  bool run(double t_end, const std::function<bool()>& stop) {
    double last_event = -SimTK::Infinity, last_report = -SimTK::Infinity;
    SimTK::Array_<SimTK::EventId> report_ids, event_ids;
    const bool time_advanced_events = sys_.hasTimeAdvancedEvents();
    for (;;) {
      if (stop()) return true;
      const double t = s_.getTime();
      double t_report = SimTK::Infinity, t_event = SimTK::Infinity;
      sys_.realize(s_, SimTK::Stage::Time);
      sys_.calcTimeOfNextScheduledReport(s_, t_report, report_ids, last_report != t);
      sys_.calcTimeOfNextScheduledEvent(s_, t_event, event_ids, last_event != t);
      if (t_report <= t) {
        realizeCounted(SimTK::Stage::Velocity);
        countEvaluationsOf(
            [&] { sys_.reportEvents(s_, SimTK::Event::Cause::Scheduled, report_ids); });
        last_report = t;
        if (stop()) return true;
        // A report changes no state: the events due keep their times, and only the next
        // report (after this instant) is asked for again.
        t_report = SimTK::Infinity;
        sys_.calcTimeOfNextScheduledReport(s_, t_report, report_ids, false);
      }
      if (t >= t_end - tol_) {
        // The end, reached within round-off (the last step ends on t_end, shortened if t_end
        // is not a whole number of steps): a report due within round-off is still made;
        // events are not handled.
        if (!(t_report <= t + tol_)) return true;
        s_.setTime(t_report);
        continue;
      }
      if (t_event <= t) {
        realizeCounted(SimTK::Stage::Velocity);
        if (!handle(SimTK::Event::Cause::Scheduled, event_ids)) return false;
        last_event = t;
        continue;
      }
      const double t_next = std::min({t_report, t_event, t_end});
      if (t_next <= t + tol_) {
        s_.setTime(t_next);
        continue;
      }
      step(endOfStep(t, t_next));
      if (!trigger_info_.empty() && !checkTriggers()) return false;
      if (time_advanced_events) {
        realizeCounted(SimTK::Stage::Velocity);
        if (!handle(SimTK::Event::Cause::TimeAdvanced, {})) return false;
      }
    }
  }

  long steps() const { return steps_; }
  long evaluations() const { return evaluations_; }

 private:
  /// Where a step from t toward the next scheduled time t_stop ends.
  double endOfStep(double t, double t_stop) const {
    if (t_stop < t + kShrinkRel * h_) return t_stop;
    if (t_stop > t + kStretchRel * h_) return t + h_;
    return t_stop;
  }

  /// Realizes through `stage`, counting a force evaluation when Dynamics was not realized.
  void realizeCounted(SimTK::Stage stage) {
    if (stage >= SimTK::Stage::Dynamics && s_.getSystemStage() < SimTK::Stage::Dynamics)
      ++evaluations_;
    sys_.realize(s_, SimTK::Stage::Time);
    sys_.prescribeQ(s_);
    sys_.realize(s_, std::min(stage, SimTK::Stage(SimTK::Stage::Position)));
    sys_.prescribeU(s_);
    sys_.realize(s_, stage);
  }

  /// Runs `f` (reporters, handlers) and counts the force evaluation it may have done.
  template <class F>
  void countEvaluationsOf(F&& f) {
    const bool had = s_.getSystemStage() >= SimTK::Stage::Dynamics;
    f();
    if (!had && s_.getSystemStage() >= SimTK::Stage::Dynamics) ++evaluations_;
  }

  bool handle(SimTK::Event::Cause cause, const SimTK::Array_<SimTK::EventId>& ids) {
    SimTK::HandleEventsResults result;
    countEvaluationsOf([&] {
      sys_.handleEvents(s_, cause, ids, SimTK::HandleEventsOptions(kEventAccuracy), result);
    });
    if (result.getExitStatus() == SimTK::HandleEventsResults::Failed)
      throw std::runtime_error("event handler failed at t = " + std::to_string(s_.getTime()) +
                               " s: " + std::string(result.getMessage()));
    return result.getExitStatus() != SimTK::HandleEventsResults::ShouldTerminate;
  }

  /// Sets time and Y = y0 + h sum_j a_j f_j and realizes the derivatives.
  const double* evaluate(double t, const std::vector<double>& y) {
    setState(t, y);
    if (rhs_) {
      rhs_->calc(s_, fop_.data());
      ++evaluations_;
      return fop_.data();
    }
    realizeCounted(SimTK::Stage::Acceleration);
    return s_.getYDot().getContiguousScalarData();
  }

  void setState(double t, const std::vector<double>& y) {
    s_.setTime(t);
    std::copy(y.begin(), y.end(), s_.updY().updContiguousScalarData());
  }

  /// The derivatives at the step's start (after its events) into f0_, y into y0_.
  void startStep() {
    const double* f = nullptr;
    // A state a report or handler left realized to Acceleration has its derivatives already.
    if (rhs_ && trigger_info_.empty() && s_.getSystemStage() < SimTK::Stage::Acceleration) {
      rhs_->calc(s_, fop_.data());
      ++evaluations_;
      f = fop_.data();
    } else {
      realizeCounted(SimTK::Stage::Acceleration);
      if (!trigger_info_.empty()) witness0_ = s_.getEventTriggers();
      f = s_.getYDot().getContiguousScalarData();
    }
    const double* y = s_.getY().getContiguousScalarData();
    std::copy(y, y + ny_, y0_.begin());
    std::copy(f, f + ny_, f0_.begin());
    s_.autoUpdateDiscreteVariables();
  }

  // The stage formulas keep the operation order of Simbody's integrators, so "rk3", "rkm"
  // and "rk2" reproduce them to the last bit on the same step sequence.
  void step(double t1) {
    const double t0 = s_.getTime();
    const double h = t1 - t0;
    startStep();
    const std::vector<double>&y0 = y0_, &f0 = f0_;
    std::vector<double>& y = ysave_;
    switch (method_) {
      case Method::Rk3: {
        for (int i = 0; i < ny_; ++i) y[i] = y0[i] + (h / 2) * f0[i];
        copyTo(f1_, evaluate(t0 + h / 2, y));
        for (int i = 0; i < ny_; ++i) y[i] = y0[i] + h * (2 * f1_[i] - f0[i]);
        const double* f2 = evaluate(t1, y);
        for (int i = 0; i < ny_; ++i) y[i] = y0[i] + (h / 6) * (f0[i] + 4 * f1_[i] + f2[i]);
        break;
      }
      case Method::Rk4: {
        // The classic fourth-order Runge-Kutta method.
        for (int i = 0; i < ny_; ++i) y[i] = y0[i] + (h / 2) * f0[i];
        copyTo(f1_, evaluate(t0 + h / 2, y));
        for (int i = 0; i < ny_; ++i) y[i] = y0[i] + (h / 2) * f1_[i];
        copyTo(f2_, evaluate(t0 + h / 2, y));
        for (int i = 0; i < ny_; ++i) y[i] = y0[i] + h * f2_[i];
        const double* f3 = evaluate(t1, y);
        for (int i = 0; i < ny_; ++i)
          y[i] = y0[i] + (h / 6) * (f0[i] + 2 * f1_[i] + 2 * f2_[i] + f3[i]);
        break;
      }
      case Method::Rkm: {
        for (int i = 0; i < ny_; ++i) y[i] = y0[i] + (h / 3) * f0[i];
        copyTo(f1_, evaluate(t0 + h / 3, y));
        for (int i = 0; i < ny_; ++i) y[i] = y0[i] + (h / 6) * (f0[i] + f1_[i]);
        copyTo(f2_, evaluate(t0 + h / 3, y));
        for (int i = 0; i < ny_; ++i) y[i] = y0[i] + (h / 8) * (f0[i] + 3 * f2_[i]);
        copyTo(f3_, evaluate(t0 + h / 2, y));
        for (int i = 0; i < ny_; ++i) y[i] = y0[i] + (h / 2) * (f0[i] - 3 * f2_[i] + 4 * f3_[i]);
        const double* f4 = evaluate(t1, y);
        for (int i = 0; i < ny_; ++i) y[i] = y0[i] + (h / 6) * (f0[i] + 4 * f3_[i] + f4[i]);
        break;
      }
      case Method::Rk2: {
        for (int i = 0; i < ny_; ++i) y[i] = y0[i] + h * f0[i];
        const double* f1 = evaluate(t1, y);
        for (int i = 0; i < ny_; ++i) y[i] = y0[i] + (h / 2) * (f0[i] + f1[i]);
        break;
      }
      case Method::SemiExplicitEuler: {
        // u and z explicit; then q with the new u through N(q0) (the identity for Pins),
        // with the state still at q0 so the Position stage stays valid for multiplyByN.
        for (int i = nq_; i < ny_; ++i) y[i] = y0[i] + h * f0[i];
        std::copy(y.begin() + nq_, y.begin() + nq_ + nu_, u_.updContiguousScalarData());
        sys_.multiplyByN(s_, u_, qdot_);
        const double* qdot = qdot_.getContiguousScalarData();
        for (int i = 0; i < nq_; ++i) y[i] = y0[i] + h * qdot[i];
        break;
      }
    }
    setState(t1, y);
    ++steps_;
  }

  void copyTo(std::vector<double>& dst, const double* src) const {
    std::copy(src, src + ny_, dst.begin());
  }

  /// Handles the triggered events whose witness changed sign over the last step in a
  /// direction they watch. Returns false when a handler asked to terminate.
  bool checkTriggers() {
    realizeCounted(SimTK::Stage::Acceleration);
    const SimTK::Vector& w1 = s_.getEventTriggers();
    SimTK::Array_<SimTK::EventId> fired;
    for (int i = 0; i < w1.size() && i < witness0_.size(); ++i) {
      const auto seen =
          SimTK::Event::classifyTransition(SimTK::sign(witness0_[i]), SimTK::sign(w1[i]));
      if (SimTK::Event::maskTransition(seen, trigger_info_[i].calcTransitionMask()) !=
          SimTK::Event::NoEventTrigger)
        fired.push_back(trigger_info_[i].getEventId());
    }
    if (fired.empty()) return true;
    return handle(SimTK::Event::Cause::Triggered, fired);
  }

  const SimTK::MultibodySystem& sys_;
  SimTK::State& s_;
  Method method_;
  double h_, tol_;
  int ny_ = 0, nq_ = 0, nu_ = 0;
  const OperatorRhs* rhs_;
  std::vector<double> y0_, f0_, f1_, f2_, f3_, ysave_, fop_;
  SimTK::Vector u_, qdot_;
  SimTK::Array_<SimTK::EventTriggerInfo> trigger_info_;
  SimTK::Vector witness0_;
  long steps_ = 0, evaluations_ = 0;
};

}  // namespace

void installStopSignalHandlers() {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
}

bool stopRequested() {
  return g_stop;
}

void clearStopRequest() {
  g_stop = false;
}

RunResult simulate(SimTK::MultibodySystem& system, RunMonitor& monitor, SimTK::State& state,
                   double t_end, const IntegratorSettings& settings, const RunHooks& hooks) {
  const Method method = parseMethod(settings.method);
  if (!(settings.step > 0)) throw std::invalid_argument("integrator step must be > 0 s");
  RunResult result;
  std::string reason;
  const auto start = Clock::now();
  Progress progress(t_end, start);
  // Rows at the output period; the samples (monitors, guards) at their own period, every
  // step by default; stop requests and progress at both, or every 1 ms when neither runs.
  const bool sampling = static_cast<bool>(hooks.sample) || static_cast<bool>(hooks.guard);
  const double output_period = hooks.output && hooks.output_period > 0 ? hooks.output_period : 0;
  double sample_period = 0;
  if (sampling)
    sample_period = hooks.sample_period > 0 ? hooks.sample_period : settings.step;
  else if (output_period == 0)
    sample_period = kIdleCheckPeriod;
  monitor.setPeriods(output_period, sample_period);
  double last_output = -1;
  auto output = [&](const SimTK::State& s) {
    if (!hooks.output || s.getTime() <= last_output) return;  // one row per instant
    last_output = s.getTime();
    hooks.output(s);
  };
  monitor.setCallback([&](const SimTK::State& s, bool output_due, bool sample_due) {
    if (output_due) output(s);
    if (hooks.progress) progress.update(s.getTime());
    if (sample_due && hooks.sample) hooks.sample(s);
    if (sample_due && hooks.guard) {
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
  bool terminated = false;
  if (usesSimbodyStepper(settings.method)) {
    auto integ = makeIntegrator(system, method, settings.step);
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
      if (t >= t_end - kSameInstantRel * settings.step) break;
      const auto status = ts.stepTo(std::min(t_end, t + kChunk));
      if (status == SimTK::Integrator::EndOfSimulation) {
        terminated = true;
        break;
      }
    }
    state = ts.getState();
    result.steps = integ->getNumStepsTaken();
    result.realizations = integ->getNumRealizations();
  } else {
    FixedStepLoop loop(system, state, method, settings.step, settings.rhs);
    if (hooks.output) {
      system.realize(state, SimTK::Stage::Acceleration);
      output(state);
    }
    terminated = !loop.run(t_end, [&] { return monitor.stopRequested() || g_stop; });
    result.steps = loop.steps();
    result.realizations = loop.evaluations();
  }
  monitor.setCallback({});
  monitor.setPeriods(0, 0);  // a later use of the system sees no reports of this run
  result.t_end = state.getTime();
  result.completed = reason.empty() && !g_stop && !terminated &&
                     result.t_end >= t_end - kSameInstantRel * settings.step;
  // A run stopped between two output instants (a signal lands at any step) still writes
  // the row of the state it stopped at, so its last row is at its end time.
  if (!result.completed && hooks.output && hooks.output_period > 0 &&
      state.getTime() > last_output) {
    try {
      system.realize(state, SimTK::Stage::Acceleration);
      output(state);
    } catch (const std::exception&) {
      // A state that cannot be realized (the guard saw why) has no row to give.
    }
  }
  if (result.completed)
    result.ended_by = "completed";
  else if (!reason.empty())
    result.ended_by = reason;
  else
    result.ended_by = terminated ? "terminated by an event handler" : "interrupted";
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace shearer
