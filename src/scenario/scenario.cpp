#include "scenario/scenario.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>

namespace shearer {
namespace {

constexpr double kRpm = 2.0 * M_PI / 60.0;
/// Coordinated scheme: the haul dip aims the steady load at this fraction of the room left
/// for acceleration, so the delayed load reaches the room in about half a pick interval.
constexpr double kDipDepth = 0.8;
/// Coordinated scheme: a full haul-speed change takes this long, s (the haul drive's own
/// ramp); the commanded haul speed moves at most v0 / kHaulRampS.
constexpr double kHaulRampS = 0.1;
/// Coordinated scheme: the haul is never commanded below this fraction of its start value
/// (the shearer keeps moving; the load law's chip depth stays away from zero).
constexpr double kHaulMinRel = 0.2;
/// Coordinated scheme: time constant of the load-estimate filters, s: as fast as the 20 Hz
/// current filter (8 ms), slow enough to average the DTC torque ripple (kHz).
constexpr double kEstimateTau = 0.02;
/// Coordinated scheme: at the target, a new target this much higher (relative) starts the
/// speed rising again; below it the estimate's ripple (about 0.1 % filtered) is ignored.
constexpr double kRetargetRel = 0.002;
/// Naive scheme 2: pause after the haul is restored before the current is looked at again,
/// s (the chip depth follows the haul within one pick interval, 0.67 s at 30 r/min; the
/// filtered current has settled well before the end of the pause and the ramp together).
constexpr double kNaive2PauseS = 0.5;
/// Rated point: the slip is bisected to this relative width (the torque then agrees to
/// about the same fraction, far below the estimate's own accuracy).
constexpr double kRatedSlipRel = 1e-9;

/// Stages of naive scheme 2 as a controller.
enum class Naive2Stage {
  Watching,  ///< waiting for i_rms above the allowable value
  HaulDown,  ///< haul ramping down
  SpeedUp,   ///< speed ramping up one step
  HaulUp     ///< haul ramping back, then a pause to settle
};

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
  Naive2Stage naive2_stage = Naive2Stage::Watching;
  double stage_end = 0;
  double v0 = 0;  // haul speed when the scheme started, m/s
  // Coordinated scheme: filtered load (motor side, acceleration torque removed, N m),
  // acceleration (rad/s^2) and chip advance (m); the history of drum angle (rad) and haul
  // position (m) over the last pick spacing, oldest first.
  double T_f = 0, alpha_f = 0, w_prev = 0, adv_f = 0;
  bool filt_init = false;
  double x_haul = 0;
  std::deque<std::pair<double, double>> history;
  double w_op = 0;  // speed at activation, rad/s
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
      : SimTK::PeriodicEventHandler(p.period), train_(t), p_(p), mem_(m) {
    if (p_.kind == Supervisor::Coordinated) mem_.log.T_allow = allowableTorque(t, p_.I_allow);
  }

  void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override {
    const double t = s.getTime();
    // The coordinated scheme's load estimate runs from the start, so it has settled and its
    // record spans a pick spacing by the time the scheme is armed.
    if (p_.kind == Supervisor::Coordinated && t < p_.t_arm) coordinated(s);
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
        coordinated(s);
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
    switch (mem_.naive2_stage) {
      case Naive2Stage::Watching:
        if (!(mem_.triggered && i > p_.I_allow) || mem_.w_cmd >= p_.w_max) return;
        mem_.log.cycles++;
        mem_.v0 = train_.getHaulSpeed(s);
        train_.setHaulRamp(s, t, t + T, p_.v_low);
        mem_.naive2_stage = Naive2Stage::HaulDown;
        mem_.stage_end = t + T;
        break;
      case Naive2Stage::HaulDown:
        if (t < mem_.stage_end) return;
        {
          const double w1 = std::min(p_.w_max, mem_.w_cmd * (1.0 + p_.step_rel));
          train_.setSpeedRamp(s, t, t + T, w1);
          mem_.w_cmd = w1;
        }
        mem_.naive2_stage = Naive2Stage::SpeedUp;
        mem_.stage_end = t + T;
        break;
      case Naive2Stage::SpeedUp:
        if (t < mem_.stage_end) return;
        train_.setHaulRamp(s, t, t + T, mem_.v0);
        mem_.naive2_stage = Naive2Stage::HaulUp;
        mem_.stage_end = t + T + kNaive2PauseS;
        break;
      case Naive2Stage::HaulUp:
        if (t < mem_.stage_end) return;
        mem_.naive2_stage = Naive2Stage::Watching;
        mem_.triggered = i > p_.I_allow;
        break;
    }
  }

  // The chip advance the load law sees now: the haul travel while the drum turned through
  // the last pick spacing 2 pi / m_l (docs/theory.md section 4, the delayed chip depth),
  // from the supervisor's own record of drum angle and haul position. Until the record
  // spans one pick spacing, the steady value 2 pi v / (w_d m_l).
  double chipAdvance(const SimTK::State& s) const {
    const Model& md = train_.model();
    const double spacing = 2.0 * M_PI / md.drum.m_l;
    const double theta = train_.drum().getOneQ(s, 0);
    const double v = train_.getHaulSpeed(s);
    mem_.x_haul += v * p_.period;
    auto& h = mem_.history;
    h.emplace_back(theta, mem_.x_haul);
    while (h.size() > 2 && h[1].first <= theta - spacing) h.pop_front();
    const double theta_back = theta - spacing;
    if (h.size() < 2 || h.front().first > theta_back)
      return quasiStaticAdvance(v, train_.drumSpeed(s), md.drum.m_l);
    const auto& a = h[0];
    const auto& b = h[1];
    const double f = b.first > a.first ? (theta_back - a.first) / (b.first - a.first) : 0.0;
    return mem_.x_haul - (a.second + f * (b.second - a.second));
  }

  // Haul speed (m/s) at which the steady load at motor speed w (rad/s) is T (N m): the load
  // law M ~ sigma_t advance^2 with advance = 2 pi v / (w_d m_l), scaled by the coefficient
  // K = T_load / advance^2 the estimate measures.
  double haulFor(double w, double T, double K) const {
    const Model& md = train_.model();
    const double w_d = w / totalRatio(md);
    return w_d * md.drum.m_l / (2.0 * M_PI) * std::sqrt(std::max(0.0, T) / K);
  }

  // Moves the haul speed toward v (clamped to [kHaulMinRel v0, v0]) at the haul drive's rate.
  void moveHaul(SimTK::State& s, double v) const {
    const double t = s.getTime();
    const double v_goal = std::clamp(v, kHaulMinRel * mem_.v0, mem_.v0);
    const double v_now = train_.getHaulSpeed(s);
    const double step = mem_.v0 * p_.period / kHaulRampS;
    const double v_next = v_now + std::clamp(v_goal - v_now, -step, step);
    train_.setHaulRamp(s, t, t + p_.period, v_next);
    mem_.log.v_min = std::min(mem_.log.v_min, v_next);
  }

  // Coordinated: a load estimate without the acceleration torque, re-evaluated every period,
  // gives the load coefficient K = T_load / advance^2 and with it the target speed at which
  // the full haul speed loads the motor with margin x T_allow (T_allow from the rated point).
  // The haul is dipped first, until load plus acceleration torque fit under that cap; the
  // speed then rises toward the target (which follows the estimate as it settles) with the
  // haul tied to it, and at the target the haul returns to its start value (or stays as low
  // as the speed limit requires).
  void coordinated(SimTK::State& s) const {
    const double t = s.getTime();
    const double w = train_.motorSpeed(s);
    const double a = p_.period / (kEstimateTau + p_.period);
    const double adv = chipAdvance(s);
    if (!mem_.filt_init) {
      mem_.T_f = train_.motorTorque(s);
      mem_.w_prev = w;
      mem_.adv_f = adv;
      mem_.filt_init = true;
    }
    const double alpha = (w - mem_.w_prev) / p_.period;
    mem_.w_prev = w;
    mem_.T_f += a * (train_.motorTorque(s) - mem_.T_f);
    mem_.alpha_f += a * (alpha - mem_.alpha_f);
    mem_.adv_f += a * (adv - mem_.adv_f);
    if (t < p_.t_arm || !mem_.triggered) return;
    SupervisorLog& log = mem_.log;
    if (log.stage == CoordinatedStage::Watching) {
      mem_.w_op = mem_.w_cmd;
      mem_.v0 = train_.getHaulSpeed(s);
      log.v_min = mem_.v0;
      log.stage = CoordinatedStage::MakingRoom;
    }
    const double T_load = mem_.T_f - p_.J_total * mem_.alpha_f;
    // Nothing to scale without a cutting load (no haul, or the drum not yet cutting).
    if (!(T_load > 0) || !(mem_.adv_f > 0)) return;
    const double K = T_load / (mem_.adv_f * mem_.adv_f);
    const double T_cap = p_.margin * log.T_allow;
    const double T_acc = p_.J_total * p_.raise_rate;
    // The full-haul load at the activation speed, and the speed that brings it to the cap.
    const double T_full =
        K * std::pow(quasiStaticAdvance(mem_.v0, mem_.w_op / totalRatio(train_.model()),
                                        train_.model().drum.m_l),
                     2);
    log.T_load_est = T_full;
    log.w_target = std::clamp(mem_.w_op * std::sqrt(T_full / T_cap), mem_.w_op, p_.w_max);
    switch (log.stage) {
      case CoordinatedStage::Watching:
        break;
      case CoordinatedStage::MakingRoom:
        moveHaul(s, haulFor(mem_.w_cmd, kDipDepth * (T_cap - T_acc), K));
        if (T_load <= T_cap - T_acc) log.stage = CoordinatedStage::Raising;
        break;
      case CoordinatedStage::Raising: {
        const double w_ref = std::min(log.w_target, mem_.w_cmd + p_.raise_rate * p_.period);
        setSpeed(s, std::max(w_ref, mem_.w_cmd));
        const bool arrived = mem_.w_cmd >= log.w_target;
        moveHaul(s, haulFor(mem_.w_cmd, arrived ? T_cap : T_cap - T_acc, K));
        if (arrived) log.stage = CoordinatedStage::Holding;
        break;
      }
      case CoordinatedStage::Holding:
        moveHaul(s, haulFor(mem_.w_cmd, T_cap, K));
        if (log.w_target > mem_.w_cmd * (1.0 + kRetargetRel)) log.stage = CoordinatedStage::Raising;
        break;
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

RatedPoint calcRatedPoint(const Model& m) {
  if (!(m.motor.I_rated > 0) || !(m.motor.V_rated > 0))
    throw std::invalid_argument("rated point: the model has no rated current or voltage");
  const InductionMachineParams mp = machineParams(m.motor);
  const double V_ph = m.motor.V_rated / std::sqrt(3.0);
  const double f = m.motor.f_rated;
  // The stator current grows with the slip from the no-load current: bisect on [0, 1].
  double lo = 0, hi = 1;
  if (calcEquivalentCircuit(mp, V_ph, f, hi).I_s_rms < m.motor.I_rated)
    throw std::invalid_argument("rated point: the rated current exceeds the locked-rotor current");
  while (hi - lo > kRatedSlipRel * hi) {
    const double mid = 0.5 * (lo + hi);
    (calcEquivalentCircuit(mp, V_ph, f, mid).I_s_rms < m.motor.I_rated ? lo : hi) = mid;
  }
  const EquivalentCircuitPoint pt = calcEquivalentCircuit(mp, V_ph, f, 0.5 * (lo + hi));
  return {pt.T_e, pt.w_m, pt.I_s_rms};
}

double allowableTorque(const DriveTrain& t, double I_allow) {
  const RatedPoint r = calcRatedPoint(t.model());
  return torqueAtCurrent(I_allow, r.I, r.T, t.noLoadCurrent());
}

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
