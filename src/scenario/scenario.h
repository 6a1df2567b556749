// Scenarios: named, documented schedules of ramps and seam changes, and the controllers of
// the closed-loop and coordinated schemes, applied to a DriveTrain by Simbody event
// handlers (scheduled events start ramps; a triggered event fires on the filtered RMS
// current; periodic events run the supervisory controllers).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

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

/// Supervisory control on top of the drive: none (scheduled scenario), the paper's Fig. 8
/// current feedback (closed_loop), or the coordinated drum/haul scheme.
enum class Supervisor { None, NaiveScheme1, NaiveScheme2, Coordinated };

/// Settings of the supervisory controllers. Speeds in rad/s, haul in m/s, currents in A.
struct SupervisorParams {
  Supervisor kind = Supervisor::None;
  double t_arm = 0;        ///< controller active from this time, s
  double I_allow = 0;      ///< allowable filtered RMS current, A
  double w_max = 0;        ///< motor speed limit, rad/s
  double raise_rate = 0;   ///< naive scheme 1: speed-reference rate while i_rms > I_allow, rad/s^2
  double period = 1e-3;    ///< controller period, s
  double step_rel = 0.10;  ///< naive scheme 2: speed raise per cycle, relative
  double phase_s = 1.0;    ///< naive scheme 2 / coordinated: duration of each ramp, s
  double v_low = 0;        ///< naive scheme 2: reduced haul speed, m/s
  double J_total = 0;      ///< coordinated: inertia on the motor axis, kg m^2
  double margin = 0.97;    ///< coordinated: aim at this fraction of the allowable torque
};

/// Stages of the coordinated supervisor.
enum class CoordinatedStage {
  Watching,    ///< not triggered yet: the load estimate runs, nothing is commanded
  MakingRoom,  ///< haul dipped; waiting until load + acceleration torque fit the cap
  Raising,     ///< speed reference rising toward the target, haul tied to the speed
  Holding      ///< at the target: haul restored (or held where the speed limit needs it)
};

/// A scenario: everything it schedules, in SI units.
struct Scenario {
  std::string name;
  std::string description;
  double duration = 6.0;         ///< s
  double t_settle = 0.5;         ///< end of the start-up transient, s
  double t_change = 1.0;         ///< start of the scheme, s
  double t_change_end = 2.0;     ///< end of the scheduled change, s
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
/// or Coordinated) watches i_rms against I_allow (A). raise_rate in rad/s^2; the speed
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

/// What the supervisory controller did, for the summary (filled during the run).
struct SupervisorLog {
  double t_trigger = -1;  ///< first time i_rms crossed I_allow after arming, s (-1: never)
  double t_limit = -1;    ///< first time the speed reference reached w_max, s (-1: never)
  double w_ref_max = 0;   ///< highest speed reference commanded, rad/s
  double w_target = 0;    ///< coordinated: latest target speed of the load estimate, rad/s
  double T_load_est = 0;  ///< coordinated: latest load estimate at full haul, N m (motor side)
  double T_allow = 0;     ///< coordinated: torque at the allowable current, N m
  double v_min = 0;       ///< coordinated: lowest haul speed commanded, m/s
  CoordinatedStage stage = CoordinatedStage::Watching;  ///< coordinated: stage at the end
  int cycles = 0;                                       ///< naive scheme 2 cycles started
};

/// Adds the scenario's event handlers to the train's system. Call before the state is
/// made (DriveTrain::makeState). Returns the supervisor's log (owned by the system).
const SupervisorLog& attachScenario(DriveTrain& train, const Scenario& scenario);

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
