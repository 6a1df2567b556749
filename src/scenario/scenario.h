// Scenarios: named, documented schedules of ramps and seam changes, and the controllers of
// the closed-loop and coordinated schemes, applied to a DriveTrain by Simbody event
// handlers (scheduled events start ramps; a triggered event fires on the filtered RMS
// current; periodic events run the supervisory laws of scenario/supervisor_law.h, whose
// memory is a discrete variable of the State).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scenario/supervisor_law.h"
#include "system/drive_train.h"

namespace shearer {

/// A linear change of a reference from its present value to `target` over [t0, t1].
struct RampEvent {
  double t0 = 0;      ///< start, s
  double t1 = 0;      ///< end, s (>= t0)
  double target = 0;  ///< final value: motor speed rad/s, or haul speed m/s
};

/// A change of the coal's tensile strength at time t.
struct SeamEvent {
  double t = 0;        ///< s
  double sigma_t = 0;  ///< Pa
};

/// A named interval shown on figures and used for the statistics.
struct Phase {
  std::string name;
  double t0 = 0, t1 = 0;  ///< s
};

/// A scenario: everything it schedules, in SI units.
struct Scenario {
  std::string name;
  std::string description;
  double duration = 6.0;      ///< s
  double t_settle = 0.5;      ///< end of the start-up transient, s
  double t_change = 1.0;      ///< start of the scheme, s
  double t_change_end = 2.0;  ///< end of the scheduled change, s
  /// Motor speed of the operating point the scheme starts from (the model's), rad/s; the
  /// "before" window needs the motor there (analysis/scheme_metrics.h). 0: not known.
  double w_operating = 0;
  std::vector<RampEvent> speed;  ///< motor speed-reference ramps (target rad/s)
  std::vector<RampEvent> haul;   ///< haul speed ramps (target m/s)
  std::vector<SeamEvent> seam;   ///< tensile-strength changes
  std::vector<Phase> phases;
  SupervisorParams supervisor;
};

/// The paper's scheme 1: the motor speed rises by `rise` (relative) over [t0, t0 + ramp_s]
/// at constant haul speed. Defaults from the model's operating point.
Scenario makeScheme1(const Model& m, double rise = 0.10, double t0 = 1.0, double ramp_s = 1.0,
                     double duration = 6.0);
/// The paper's scheme 2: haul down to haul_low_rel of its value over [t0, t0 + T], motor
/// speed up by `rise` over the next T, haul back over the third T.
Scenario makeScheme2(const Model& m, double rise = 0.10, double haul_low_rel = 2.0 / 3.0,
                     double t0 = 1.0, double ramp_s = 1.0, double duration = 6.0);

/// The paper's Fig. 8 logic as a controller: the model cuts the soft seam until t_harden,
/// then the hard one; from then on the supervisor `kind` (NaiveScheme1 or NaiveScheme2,
/// or Coordinated; or Custom, whose law the caller sets in supervisor.custom_law) watches
/// i_rms against I_allow (A). raise_rate in rad/s^2; the speed
/// limit is (1 + rise) times the operating speed.
Scenario makeClosedLoop(const Model& m, Supervisor kind, double I_allow, double raise_rate,
                        double J_total, double t_harden = 1.0, double rise = 0.10,
                        double duration = 6.0);
/// Coordinated drum and haul speed change from the operating point at t0 (beyond the
/// paper): the supervisor's load estimate removes J_total dw/dt (kg m^2) from the motor
/// torque, sets the target speed, and dips the haul speed just enough during the
/// acceleration. raise_rate: rad/s^2; the speed limit is (1 + rise) times the operating
/// speed.
Scenario makeCoordinated(const Model& m, double I_allow, double raise_rate, double J_total,
                         double t0 = 1.0, double rise = 0.10, double duration = 6.0);

/// The scenario as JSON (SI units, keys with units), for summary.json.
nlohmann::json toJson(const Scenario& s);

class SupervisorMemoryElement;

/// An attached scenario's handle on its supervisor: the supervisor's memory is a discrete
/// variable of the train's states (a copied State is a full snapshot), read here from any
/// state of the system the scenario was attached to. Valid while the train lives.
class AttachedScenario {
 public:
  /// What the supervisor did up to state s (default values for Supervisor::None).
  SupervisorLog log(const SimTK::State& s) const;
  /// The supervisor's whole memory in state s.
  const SupervisorState& supervisorState(const SimTK::State& s) const;

 private:
  friend AttachedScenario attachScenario(DriveTrain& train, const Scenario& scenario);
  const SupervisorMemoryElement* memory_ = nullptr;
};

/// Adds the scenario's event handlers, and the element that keeps the supervisor's memory
/// in the State, to the train's system. Call before the state is made
/// (DriveTrain::makeState). The handle reads the supervisor's log from a state, e.g. the
/// final state of the run.
AttachedScenario attachScenario(DriveTrain& train, const Scenario& scenario);

/// Torque at filtered RMS current I (A) for a machine carrying T0 (N m) at I0 (A), with
/// the no-load (magnetizing) RMS current I_nl (A): the torque-producing current is the
/// quadrature part sqrt(I^2 - I_nl^2) at constant flux. N m.
double torqueAtCurrent(double I, double I0, double T0, double I_nl);

/// The motor's rated point: the torque (N m) and speed (rad/s) at which the machine on its
/// rated supply (star: V_rated / sqrt(3) per winding at f_rated) draws the rated current
/// I_rated, from the equivalent circuit (docs/theory.md section 5).
struct RatedPoint {
  double T = 0;  ///< N m
  double w = 0;  ///< rad/s
  double I = 0;  ///< A RMS
};
/// Throws std::invalid_argument when the model has no rated current or voltage.
RatedPoint calcRatedPoint(const Model& m);

/// Torque the allowable current I_allow (A) carries, from the rated point and the drive's
/// no-load current: torqueAtCurrent(I_allow, I_rated, T_rated, I_nl). N m. Independent of
/// the present reading, so it is right while the current is still settling.
double allowableTorque(const DriveTrain& t, double I_allow);

}  // namespace shearer
