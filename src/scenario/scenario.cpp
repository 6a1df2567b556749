#include "scenario/scenario.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>

namespace shearer {
namespace {

constexpr double kRpm = 2.0 * M_PI / 60.0;
/// Coordinated scheme: the haul dip aims the steady load at this fraction of the room left
/// for acceleration, so the delayed load reaches the room in about half a pick interval.
constexpr double kDipDepth = 0.8;
/// Coordinated scheme: haul-speed changes take this long, s (the haul drive's own ramp).
constexpr double kHaulRampS = 0.1;

/// A handler that runs `action` once at time t.
class OneShot : public SimTK::ScheduledEventHandler {
 public:
  OneShot(double t, std::function<void(SimTK::State&)> action)
      : t_(t), action_(std::move(action)) {}
  SimTK::Real getNextEventTime(const SimTK::State& s, bool includeCurrentTime) const override {
    const double now = s.getTime();
    if (t_ > now || (includeCurrentTime && t_ == now)) return t_;
    return SimTK::Infinity;
  }
  void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override { action_(s); }

 private:
  double t_;
  std::function<void(SimTK::State&)> action_;
};

/// Shared by the trigger and the supervisor: the controller's own memory. It lives here,
/// not in the State: a run is one forward pass and nothing restores earlier states.
struct SupervisorMemory {
  SupervisorLog log;
  bool triggered = false;
  bool started = false;
  double w_cmd = 0;
  // Naive scheme 2 sequencing.
  int stage = 0;
  double stage_end = 0;
  // Coordinated scheme.
  double T_f = 0, alpha_f = 0, w_prev = 0;
  bool filt_init = false;
  double w0 = 0, v0 = 0, t_ramp0 = 0;
};

/// Fires when the filtered RMS current rises through the allowable value.
class CurrentTrigger : public SimTK::TriggeredEventHandler {
 public:
  CurrentTrigger(const DriveTrain& t, const SupervisorParams& p, SupervisorMemory& m)
      : SimTK::TriggeredEventHandler(SimTK::Stage::Velocity), train_(t), p_(p), mem_(m) {
    getTriggerInfo().setTriggerOnRisingSignTransition(true);
    getTriggerInfo().setTriggerOnFallingSignTransition(false);
  }
  SimTK::Real getValue(const SimTK::State& s) const override {
    const double i = train_.rmsCurrent(s);
    if (s.getTime() < p_.t_arm || !std::isfinite(i)) return -1.0;
    return i - p_.I_allow;
  }
  void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override {
    if (mem_.log.t_trigger < 0) mem_.log.t_trigger = s.getTime();
    mem_.triggered = true;
  }

 private:
  const DriveTrain& train_;
  const SupervisorParams& p_;
  SupervisorMemory& mem_;
};

/// The supervisory controllers, sampled every p.period.
class SupervisorHandler : public SimTK::PeriodicEventHandler {
 public:
  SupervisorHandler(const DriveTrain& t, const SupervisorParams& p, SupervisorMemory& m)
      : SimTK::PeriodicEventHandler(p.period), train_(t), p_(p), mem_(m) {}

  void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override {
    const double t = s.getTime();
    if (t < p_.t_arm) return;
    const double i = train_.rmsCurrent(s);
    if (!mem_.started) {
      mem_.started = true;
      mem_.w_cmd = train_.getSpeedReference(s);
      // Already above the threshold when armed: that is a trigger too.
      if (std::isfinite(i) && i > p_.I_allow && !mem_.triggered) {
        mem_.triggered = true;
        if (mem_.log.t_trigger < 0) mem_.log.t_trigger = t;
      }
    }
    switch (p_.kind) {
      case Supervisor::NaiveScheme1:
        naive1(s, i);
        break;
      case Supervisor::NaiveScheme2:
        naive2(s, i);
        break;
      case Supervisor::Coordinated:
        coordinated(s, i);
        break;
      case Supervisor::None:
        break;
    }
    mem_.log.w_ref_max = std::max(mem_.log.w_ref_max, train_.getSpeedReference(s));
    if (mem_.log.t_limit < 0 && train_.getSpeedReference(s) >= p_.w_max - 1e-9)
      mem_.log.t_limit = t;
  }

 private:
  void setSpeed(SimTK::State& s, double w) const {
    mem_.w_cmd = std::min(w, p_.w_max);
    train_.setSpeedReference(s, mem_.w_cmd);
  }

  // The paper's Fig. 8 with scheme 1: while the current reads above the allowable value,
  // raise the speed; the current of acceleration is read as load.
  void naive1(SimTK::State& s, double i) const {
    if (mem_.triggered && i > p_.I_allow) setSpeed(s, mem_.w_cmd + p_.raise_rate * p_.period);
  }

  // Scheme 2 as a controller: on a trigger, haul down, speed up one step, haul back; then
  // look again after a settling pause.
  void naive2(SimTK::State& s, double i) const {
    const double t = s.getTime();
    const double T = p_.phase_s;
    if (mem_.stage == 0) {
      if (!(mem_.triggered && i > p_.I_allow) || mem_.w_cmd >= p_.w_max) return;
      mem_.log.cycles++;
      mem_.v0 = train_.getHaulSpeed(s);
      train_.setHaulRamp(s, t, t + T, p_.v_low);
      mem_.stage = 1;
      mem_.stage_end = t + T;
    } else if (mem_.stage == 1 && t >= mem_.stage_end) {
      const double w1 = std::min(p_.w_max, mem_.w_cmd * (1.0 + p_.step_rel));
      train_.setSpeedRamp(s, t, t + T, w1);
      mem_.w_cmd = w1;
      mem_.stage = 2;
      mem_.stage_end = t + T;
    } else if (mem_.stage == 2 && t >= mem_.stage_end) {
      train_.setHaulRamp(s, t, t + T, mem_.v0);
      mem_.stage = 3;
      mem_.stage_end = t + T + 0.5;  // the ramp plus a pause to settle
    } else if (mem_.stage == 3 && t >= mem_.stage_end) {
      mem_.stage = 0;
      mem_.triggered = i > p_.I_allow;
    }
  }

  // Coordinated: a load estimate with the acceleration torque removed sets the target
  // speed; the haul speed is lowered just enough that load plus acceleration torque stay
  // under the allowable torque, and restored as the speed rises.
  void coordinated(SimTK::State& s, double i) const {
    const double t = s.getTime();
    const double w = train_.motorSpeed(s);
    const double T_e = train_.motorTorque(s);
    const double tau = 0.02;  // s, estimate filter, as fast as the 20 Hz current filter
    const double a = p_.period / (tau + p_.period);
    if (!mem_.filt_init) {
      mem_.T_f = T_e;
      mem_.w_prev = w;
      mem_.filt_init = true;
    }
    const double alpha = (w - mem_.w_prev) / p_.period;
    mem_.w_prev = w;
    mem_.T_f += a * (T_e - mem_.T_f);
    mem_.alpha_f += a * (alpha - mem_.alpha_f);
    const double T_load = mem_.T_f - p_.J_total * mem_.alpha_f;
    if (!mem_.triggered) return;
    SupervisorLog& log = mem_.log;
    const double T_acc = p_.J_total * p_.raise_rate;
    if (mem_.stage == 0) {
      // Activation: the torque the allowable current carries, and the speed at which the
      // load at full haul falls to it (M ~ (v / w)^2).
      mem_.w0 = mem_.w_cmd;
      mem_.v0 = train_.getHaulSpeed(s);
      log.T_allow = torqueAtCurrent(p_.I_allow, i, T_load, train_.noLoadCurrent());
      log.T_load_est = T_load;
      log.w_target = std::min(p_.w_max, mem_.w0 * std::sqrt(T_load / (p_.margin * log.T_allow)));
      // 1. Dip the haul speed so the load makes room for the acceleration torque; the chip
      //    depth follows the haul over one pick interval, so the dip leads the speed ramp.
      //    Aim the dip below the room needed so the room opens well within that interval.
      const double room = std::max(0.0, p_.margin * log.T_allow - T_acc);
      const double v_dip = mem_.v0 * std::sqrt(kDipDepth * room / T_load);
      train_.setHaulRamp(s, t, t + kHaulRampS, std::clamp(v_dip, 0.2 * mem_.v0, mem_.v0));
      mem_.stage = 1;
      mem_.stage_end = t;
    }
    const double T_cap = p_.margin * log.T_allow;
    if (mem_.stage == 1 && T_load <= T_cap - T_acc) {
      // 2. Room made: ramp the speed; the haul follows the speed so the steady load at the
      //    present speed stays at the room left by the acceleration torque.
      mem_.t_ramp0 = t;
      mem_.stage = 2;
    }
    if (mem_.stage == 2) {
      const double w_ref = std::min(log.w_target, mem_.w0 + p_.raise_rate * (t - mem_.t_ramp0));
      setSpeed(s, w_ref);
      const double v =
          mem_.v0 * (w_ref / mem_.w0) * std::sqrt(std::max(0.0, T_cap - T_acc) / log.T_load_est);
      train_.setHaulRamp(s, t, t + p_.period, std::clamp(v, 0.2 * mem_.v0, mem_.v0));
      if (w_ref >= log.w_target) {
        // 3. At the target speed the full haul speed gives at most the allowable load.
        train_.setHaulRamp(s, t, t + kHaulRampS, mem_.v0);
        mem_.stage = 3;
      }
    }
  }

  const DriveTrain& train_;
  const SupervisorParams& p_;
  SupervisorMemory& mem_;
};

/// Owns the supervisor memory and parameters for the lifetime of the system.
class SupervisorOwner : public SimTK::ScheduledEventReporter {
 public:
  explicit SupervisorOwner(const SupervisorParams& p) : params(p) {}
  SimTK::Real getNextEventTime(const SimTK::State&, bool) const override { return SimTK::Infinity; }
  void handleEvent(const SimTK::State&) const override {}
  SupervisorParams params;
  SupervisorMemory memory;
};

}  // namespace

double torqueAtCurrent(double I, double I0, double T0, double I_nl) {
  const double q = std::max(0.0, I * I - I_nl * I_nl);
  const double q0 = std::max(1e-12, I0 * I0 - I_nl * I_nl);
  return T0 * std::sqrt(q / q0);
}

Scenario makeScheme1(const Model& m, double rise, double t0, double ramp_s, double duration) {
  Scenario s;
  s.name = "scheme1";
  s.description =
      "Scheme 1: the motor (drum) speed is raised at constant haul speed to cut the load";
  s.duration = duration;
  s.t_change = t0;
  s.t_change_end = t0 + ramp_s;
  s.speed.push_back({t0, t0 + ramp_s, m.op.w_m * (1.0 + rise)});
  s.phases = {{"settle", 0, s.t_settle},
              {"steady before", s.t_settle, t0},
              {"speed up", t0, t0 + ramp_s},
              {"steady after", t0 + ramp_s, duration}};
  return s;
}

Scenario makeScheme2(const Model& m, double rise, double haul_low_rel, double t0, double ramp_s,
                     double duration) {
  Scenario s;
  s.name = "scheme2";
  s.description = "Scheme 2: haul speed down, motor (drum) speed up, haul speed back to its value";
  s.duration = duration;
  s.t_change = t0;
  s.t_change_end = t0 + 3 * ramp_s;
  s.haul.push_back({t0, t0 + ramp_s, m.op.v_q * haul_low_rel});
  s.speed.push_back({t0 + ramp_s, t0 + 2 * ramp_s, m.op.w_m * (1.0 + rise)});
  s.haul.push_back({t0 + 2 * ramp_s, t0 + 3 * ramp_s, m.op.v_q});
  s.phases = {{"settle", 0, s.t_settle},
              {"steady before", s.t_settle, t0},
              {"haul down", t0, t0 + ramp_s},
              {"speed up", t0 + ramp_s, t0 + 2 * ramp_s},
              {"haul up", t0 + 2 * ramp_s, t0 + 3 * ramp_s},
              {"steady after", t0 + 3 * ramp_s, duration}};
  return s;
}

Scenario makeClosedLoop(const Model& m, Supervisor kind, double I_allow, double raise_rate,
                        double J_total, double t_harden, double rise, double duration) {
  Scenario s;
  s.name = "closed_loop";
  static const char* names[] = {"none", "naive feedback with scheme 1",
                                "naive feedback with scheme 2", "coordinated"};
  s.description = std::string("Seam hardens at ") + std::to_string(t_harden) +
                  " s; current feedback (Fig. 8 of the paper): " + names[static_cast<int>(kind)];
  s.duration = duration;
  s.t_change = t_harden;
  s.t_change_end = t_harden;
  s.seam.push_back({0.0, m.coal.sigma_t_soft});
  s.seam.push_back({t_harden, m.coal.sigma_t_hard});
  s.phases = {{"settle", 0, s.t_settle},
              {"soft seam", s.t_settle, t_harden},
              {"hard seam, controller acting", t_harden, duration}};
  SupervisorParams& p = s.supervisor;
  p.kind = kind;
  p.t_arm = t_harden;
  p.I_allow = I_allow;
  p.w_max = m.op.w_m * (1.0 + rise);
  p.raise_rate = raise_rate;
  p.step_rel = rise / 2;
  p.v_low = m.op.v_q * 2.0 / 3.0;
  p.J_total = J_total;
  return s;
}

Scenario makeCoordinated(const Model& m, double I_allow, double raise_rate, double J_total,
                         double t0, double rise, double duration) {
  Scenario s;
  s.name = "coordinated";
  s.description =
      "Coordinated: drum speed up with the haul speed dipped just enough, from a load "
      "estimate without the acceleration torque";
  s.duration = duration;
  s.t_change = t0;
  s.t_change_end = t0 + rise * m.op.w_m / raise_rate;
  s.phases = {{"settle", 0, s.t_settle},
              {"steady before", s.t_settle, t0},
              {"coordinated change", t0, s.t_change_end},
              {"steady after", s.t_change_end, duration}};
  SupervisorParams& p = s.supervisor;
  p.kind = Supervisor::Coordinated;
  p.t_arm = t0;
  p.I_allow = I_allow;
  p.w_max = m.op.w_m * (1.0 + rise);
  p.raise_rate = raise_rate;
  p.J_total = J_total;
  return s;
}

nlohmann::json toJson(const Scenario& s) {
  nlohmann::json j;
  j["name"] = s.name;
  j["description"] = s.description;
  j["duration_s"] = s.duration;
  j["t_settle_s"] = s.t_settle;
  j["t_change_s"] = s.t_change;
  j["t_change_end_s"] = s.t_change_end;
  for (const auto& r : s.speed)
    j["speed_ramps"].push_back({{"t0_s", r.t0}, {"t1_s", r.t1}, {"target_rpm", r.target / kRpm}});
  for (const auto& r : s.haul)
    j["haul_ramps"].push_back({{"t0_s", r.t0}, {"t1_s", r.t1}, {"target_m_min", r.target * 60.0}});
  for (const auto& e : s.seam)
    j["seam_changes"].push_back({{"t_s", e.t}, {"sigma_t_MPa", e.sigma_t / 1e6}});
  for (const auto& p : s.phases)
    j["phases"].push_back({{"name", p.name}, {"t0_s", p.t0}, {"t1_s", p.t1}});
  const SupervisorParams& p = s.supervisor;
  static const char* kinds[] = {"none", "naive_scheme1", "naive_scheme2", "coordinated"};
  j["supervisor"] = {{"kind", kinds[static_cast<int>(p.kind)]},
                     {"t_arm_s", p.t_arm},
                     {"I_allow_A", p.I_allow},
                     {"n_max_rpm", p.w_max / kRpm},
                     {"raise_rate_rpm_s", p.raise_rate / kRpm},
                     {"period_s", p.period},
                     {"step_rel", p.step_rel},
                     {"phase_s", p.phase_s},
                     {"v_low_m_min", p.v_low * 60},
                     {"J_total_kg_m2", p.J_total},
                     {"margin", p.margin}};
  return j;
}

const SupervisorLog& attachScenario(DriveTrain& train, const Scenario& sc) {
  SimTK::MultibodySystem& sys = train.system();
  const DriveTrain* t = &train;
  for (const RampEvent& r : sc.speed)
    sys.addEventHandler(
        new OneShot(r.t0, [t, r](SimTK::State& s) { t->setSpeedRamp(s, r.t0, r.t1, r.target); }));
  for (const RampEvent& r : sc.haul)
    sys.addEventHandler(
        new OneShot(r.t0, [t, r](SimTK::State& s) { t->setHaulRamp(s, r.t0, r.t1, r.target); }));
  for (const SeamEvent& e : sc.seam)
    sys.addEventHandler(
        new OneShot(e.t, [t, e](SimTK::State& s) { t->setTensileStrength(s, e.sigma_t); }));
  auto* owner = new SupervisorOwner(sc.supervisor);
  sys.addEventReporter(owner);
  if (sc.supervisor.kind != Supervisor::None) {
    sys.addEventHandler(new CurrentTrigger(train, owner->params, owner->memory));
    sys.addEventHandler(new SupervisorHandler(train, owner->params, owner->memory));
  }
  return owner->memory.log;
}

}  // namespace shearer
