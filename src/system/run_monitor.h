// A periodic hook in the assembled system through which a run loop observes the state
// (output rows, guards, progress) and can stop the run. It is added when the system is
// built, so the states made afterwards know it; its period and callback are set per run.
#pragma once

#include <Simbody.h>

#include <functional>

namespace shearer {

class RunMonitor : public SimTK::PeriodicEventHandler {
 public:
  /// Return true from the callback to stop the run.
  using Callback = std::function<bool(SimTK::State&)>;

  RunMonitor() : SimTK::PeriodicEventHandler(1e-3) {}
  /// Period of the callback, s (> 0).
  void setPeriod(double period) { setEventInterval(period); }
  /// The callback; empty: nothing happens at the events.
  void setCallback(Callback cb) { callback_ = std::move(cb); }

  void handleEvent(SimTK::State& s, SimTK::Real, bool& terminate) const override {
    if (callback_ && callback_(s)) terminate = true;
  }

 private:
  Callback callback_;
};

}  // namespace shearer
