#include "scenario/scenario.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "forces/constants.h"

namespace shearer {
namespace {

/// Rated point: the slip is bisected to this relative width (the torque then agrees to
/// about the same fraction, far below the estimate's own accuracy).
constexpr double kRatedSlipRel = 1e-9;
/// torqueAtCurrent: the smallest squared quadrature current a reference point is taken to
/// carry, A^2 (keeps the ratio finite for a reference point at the no-load current).
constexpr double kMinQuadratureSq = 1e-12;
/// Closed loop with naive scheme 2: each cycle raises the speed by this fraction of the
/// whole allowed rise (two cycles reach the limit).
constexpr double kNaive2StepPerRise = 0.5;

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

}  // namespace

/// Owns the supervisor's memory: a discrete variable of the force subsystem, so a copied
/// State is a full snapshot of the controller. It applies no force. Its updates invalidate
/// the Report stage only: the memory feeds no force, so a handler that changes only the
/// memory leaves the state's realization (and the derivatives) valid.
class SupervisorMemoryElement : public SimTK::Force::Custom::Implementation {
 public:
  SupervisorMemoryElement(const SimTK::GeneralForceSubsystem& forces,
                          const SupervisorLawParams& params)
      : forces_(&forces), params_(params) {}

  /// The law's parameters (with the drive's constants).
  const SupervisorLawParams& params() const { return params_; }
  /// The memory in state s.
  const SupervisorState& get(const SimTK::State& s) const {
    return SimTK::Value<SupervisorState>::downcast(forces_->getDiscreteVariable(s, index_)).get();
  }
  /// The memory in state s, for a handler to change.
  SupervisorState& upd(SimTK::State& s) const {
    return SimTK::Value<SupervisorState>::downcast(forces_->updDiscreteVariable(s, index_)).upd();
  }

  void calcForce(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {}
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  void realizeTopology(SimTK::State& s) const override {
    index_ = forces_->allocateDiscreteVariable(
        s, SimTK::Stage::Report,
        new SimTK::Value<SupervisorState>(initialSupervisorState(params_)));
  }

 private:
  const SimTK::GeneralForceSubsystem* forces_;
  SupervisorLawParams params_;
  mutable SimTK::DiscreteVariableIndex index_;
};

namespace {

/// Fires when the filtered RMS current rises through the allowable value.
class CurrentTrigger : public SimTK::TriggeredEventHandler {
 public:
  CurrentTrigger(const DriveTrain& t, const SupervisorMemoryElement& m)
      : SimTK::TriggeredEventHandler(SimTK::Stage::Velocity), train_(t), mem_(m) {
    getTriggerInfo().setTriggerOnRisingSignTransition(true);
    getTriggerInfo().setTriggerOnFallingSignTransition(false);
  }
  SimTK::Real getValue(const SimTK::State& s) const override {
    const SupervisorParams& p = mem_.params().settings;
    const double i = train_.getFilteredRmsCurrent(s);
    if (s.getTime() < p.t_arm || !std::isfinite(i)) return -1.0;
    return i - p.I_allow;
  }
  void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override {
    noteTrigger(mem_.upd(s), s.getTime());
  }

 private:
  const DriveTrain& train_;
  const SupervisorMemoryElement& mem_;
};

/// The supervisory controllers, sampled every period: the readings the law needs, one
/// step of the law (src/scenario/supervisor_law.h), its commands applied to the drive.
class SupervisorHandler : public SimTK::PeriodicEventHandler {
 public:
  SupervisorHandler(const DriveTrain& t, const SupervisorMemoryElement& m)
      : SimTK::PeriodicEventHandler(m.params().settings.period), train_(t), mem_(m) {}

  void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override {
    const SupervisorLawParams& p = mem_.params();
    const SupervisorParams& sp = p.settings;
    const double t = s.getTime();
    const bool coordinated = sp.kind == Supervisor::Coordinated;
    // Only the coordinated scheme's load estimate runs before arming.
    if (t < sp.t_arm && !coordinated) return;
    SupervisorInputs in;
    in.t = t;
    if (t >= sp.t_arm) in.i_rms = train_.getFilteredRmsCurrent(s);
    in.w_ref = train_.getSpeedReference(s);
    in.v_haul = train_.getHaulSpeed(s);
    if (coordinated || sp.kind == Supervisor::Custom) {
      in.w_m = train_.getMotorSpeed(s);
      in.T_e = train_.calcMotorTorque(s);
      in.theta_d = train_.getDrumBody().getOneQ(s, 0);
      in.w_d = train_.getDrumSpeed(s);
    }
    SupervisorState& st = mem_.upd(s);
    const SupervisorCommands c = stepSupervisor(p, st, in);
    if (c.speed_reference) train_.setSpeedReference(s, *c.speed_reference);
    if (c.speed_ramp)
      train_.setSpeedRamp(s, c.speed_ramp->t0, c.speed_ramp->t1, c.speed_ramp->target);
    if (c.haul_ramp) train_.setHaulRamp(s, c.haul_ramp->t0, c.haul_ramp->t1, c.haul_ramp->target);
    if (t >= sp.t_arm) noteSpeedReference(p, st, t, train_.getSpeedReference(s));
  }

 private:
  const DriveTrain& train_;
  const SupervisorMemoryElement& mem_;
};

}  // namespace

RatedPoint calcRatedPoint(const Model& m) {
  if (!(m.motor.I_rated > 0) || !(m.motor.V_rated > 0))
    throw std::invalid_argument("rated point: the model has no rated current or voltage");
  const InductionMachineParams& mp = m.motor;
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
  const RatedPoint r = calcRatedPoint(t.getModel());
  return torqueAtCurrent(I_allow, r.I, r.T, t.calcNoLoadCurrent());
}

double torqueAtCurrent(double I, double I0, double T0, double I_nl) {
  const double q = std::max(0.0, I * I - I_nl * I_nl);
  const double q0 = std::max(kMinQuadratureSq, I0 * I0 - I_nl * I_nl);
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
  s.w_operating = m.op.w_m;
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
  s.w_operating = m.op.w_m;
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
  s.description = std::string("Seam hardens at ") + std::to_string(t_harden) +
                  " s; current feedback (Fig. 8 of the paper): " + supervisorDescription(kind);
  s.duration = duration;
  s.t_change = t_harden;
  s.t_change_end = t_harden;
  s.w_operating = m.op.w_m;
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
  p.step_rel = rise * kNaive2StepPerRise;
  // Naive scheme 2 lowers the haul to 2/3 of its operating value, as the paper's scheme 2.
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
  s.w_operating = m.op.w_m;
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
  j["n_operating_rpm"] = s.w_operating / kRadPerSPerRpm;
  for (const auto& r : s.speed)
    j["speed_ramps"].push_back(
        {{"t0_s", r.t0}, {"t1_s", r.t1}, {"target_rpm", r.target / kRadPerSPerRpm}});
  for (const auto& r : s.haul)
    j["haul_ramps"].push_back({{"t0_s", r.t0}, {"t1_s", r.t1}, {"target_m_min", r.target * 60.0}});
  for (const auto& e : s.seam)
    j["seam_changes"].push_back({{"t_s", e.t}, {"sigma_t_MPa", e.sigma_t / 1e6}});
  for (const auto& p : s.phases)
    j["phases"].push_back({{"name", p.name}, {"t0_s", p.t0}, {"t1_s", p.t1}});
  const SupervisorParams& p = s.supervisor;
  j["supervisor"] = {{"kind", supervisorKey(p.kind)},
                     {"t_arm_s", p.t_arm},
                     {"I_allow_A", p.I_allow},
                     {"n_max_rpm", p.w_max / kRadPerSPerRpm},
                     {"raise_rate_rpm_s", p.raise_rate / kRadPerSPerRpm},
                     {"period_s", p.period},
                     {"step_rel", p.step_rel},
                     {"phase_s", p.phase_s},
                     {"v_low_m_min", p.v_low * 60},
                     {"J_total_kg_m2", p.J_total},
                     {"margin", p.margin}};
  return j;
}

const SupervisorState& AttachedScenario::supervisorState(const SimTK::State& s) const {
  return memory_->get(s);
}

SupervisorLog AttachedScenario::log(const SimTK::State& s) const {
  return supervisorState(s).log;
}

AttachedScenario attachScenario(DriveTrain& train, const Scenario& sc) {
  SimTK::MultibodySystem& sys = train.updSystem();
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
  SupervisorLawParams p;
  p.settings = sc.supervisor;
  p.m_l = train.getModel().drum.m_l;
  p.total_ratio = totalRatio(train.getModel());
  if (sc.supervisor.kind == Supervisor::Coordinated)
    p.T_allow = allowableTorque(train, sc.supervisor.I_allow);
  SimTK::GeneralForceSubsystem& forces =
      SimTK::GeneralForceSubsystem::updDowncast(SimTK::ForceSubsystem::updDowncast(
          sys.updSubsystem(train.getForceSubsystem().getMySubsystemIndex())));
  auto* memory = new SupervisorMemoryElement(forces, p);
  SimTK::Force::Custom(forces, memory);
  if (sc.supervisor.kind != Supervisor::None) {
    sys.addEventHandler(new CurrentTrigger(train, *memory));
    sys.addEventHandler(new SupervisorHandler(train, *memory));
  }
  AttachedScenario a;
  a.memory_ = memory;
  return a;
}

}  // namespace shearer
