// The options of the runs in time (steady_cut, the schemes, compare, fault_study), declared
// once (app/option.h): the groups of options the runs share, the options struct of each
// scenario and the groups it has, so that an executable and its Python run function offer
// exactly the options the scenario honours.
#pragma once

#include <string>
#include <vector>

#include "analysis/run_diagnostics.h"
#include "app/option.h"
#include "scenario/supervisor_law.h"
#include "sim/run.h"

namespace shearer {

struct CommonOptions;

/// What a layer above src/ adds to a run (the video and snapshot of viz/, which src/ may not
/// see; scenarios/video_extension.h): its flags (FlagExtension) and the observers of a run.
class RunExtension : public FlagExtension {
 public:
  /// The observers of the run with options `o`; `tag` tells one of several runs of one
  /// executable apart ("" for a single run; compare: "scheme1", "scheme2", "coordinated").
  virtual std::vector<RunObserverFactory> observers(const CommonOptions& o,
                                                    const std::string& tag) const = 0;
};

/// The options every run in time takes (src/sim/run.h's, declared by declareRun()) and what
/// only an executable does with them.
struct CommonOptions : RunOptions {
  bool figures = true;  ///< --no-figures turns them off
  /// The video and snapshot (the executable's RunExtension, null: none; never owned).
  const RunExtension* extension = nullptr;
};

/// The option groups a scenario may have besides its own options (its options struct's
/// kGroups): which of the shared options its executable and Python function offer.
enum OptionGroup : unsigned {
  kGroupDrive = 1u << 0,             ///< --drive model|ideal
  kGroupFigures = 1u << 1,           ///< --no-figures
  kGroupVideo = 1u << 2,             ///< the RunExtension's flags (--video, --snapshot, ...)
  kGroupSchedule = 1u << 3,          ///< --t-change, --ramp-time: a scheduled scheme
  kGroupHaulLow = 1u << 4,           ///< --haul-low: scheme 2's reduced haul speed
  kGroupCurrentSignature = 1u << 5,  ///< --current-signature
  kGroupMaps = 1u << 6,              ///< --stft-window: the time-frequency maps
  /// Order tracking always on (fault_study): --orders names the shaft and has a default.
  kGroupOrdersAlways = 1u << 7,
  kGroupAfterWindow = 1u << 8,  ///< --after-window: the length of the "after" window
};

/// The groups of a scheme executable that draws figures and a video (scheme2).
constexpr unsigned kSchemeGroups = kGroupDrive | kGroupFigures | kGroupVideo | kGroupSchedule |
                                   kGroupHaulLow | kGroupCurrentSignature | kGroupMaps |
                                   kGroupAfterWindow;

/// The defaults of a run named `name` (its summary.json "scenario", results/<name>) of
/// `duration` s; figures on when `groups` has kGroupFigures.
CommonOptions runDefaults(const std::string& name, double duration, unsigned groups);

/// Declares the options of a run in time: --model, --out, --duration, --seed, --output-rate,
/// --step, --overspeed, --drum-speed, --haul-speed, --integrator, --start, --mesh-form,
/// --drive (kGroupDrive), --rhs, --format, --no-progress, --no-figures (kGroupFigures) and the
/// place of the extension's flags (kGroupVideo).
void declareRun(OptionVisitor& v, CommonOptions& o, unsigned groups);
/// The combination of a run's options, once all are known: an output period not shorter
/// than the step, --out not an existing file. Throws CLI::ValidationError naming the flag.
void checkRunOptions(const RunOptions& o);

/// Checks an output folder's name: not empty, not an existing file. Throws
/// CLI::ValidationError naming --out.
void checkOutFolder(const std::string& out);

/// The spec of --model: the model file, which must exist.
OptionSpec modelOption();
/// The spec of --drum-speed: the operating drum speed, r/min (0: the model's).
OptionSpec drumSpeedOption();
/// The spec of --format: csv or hdf5, the file the time series goes to (sim/recorder.h).
OptionSpec formatOption();
/// The spec of --no-figures.
OptionSpec figuresOption();

/// Declares the diagnostics of a run (--orders, --order-signal, --order-samples,
/// --order-frame, --current-signature with kGroupCurrentSignature;
/// src/analysis/run_diagnostics.h).
void declareDiagnostics(OptionVisitor& v, RunDiagnosticsOptions& d, unsigned groups);

/// Options shared by the scheme executables.
struct SchemeFlags {
  double rise_pct = 10;   ///< --rise: motor speed rise, % of the operating speed
  double t_change = 1.0;  ///< --t-change: start of the scheme, s
  double ramp_s = 1.0;    ///< --ramp-time: duration of each ramp, s
  double haul_low = 0;    ///< --haul-low: scheme 2 haul speed, m/min (0: 2/3 of the operating one)
  double I_allow = 0;     ///< --allowable-current: A (0: the motor's rated current)
  double stft_window = 0.02;  ///< --stft-window: s, 0-8000 Hz map
  /// --after-window: the "after" window is the run's last after_window_s seconds, s (it
  /// starts kAfterSettleS after the change at the earliest).
  double after_window_s = 1.0;
  /// --orders (over the run from the end of the start-up), --current-signature (over the
  /// "after" window, where the supply frequency is steady), and their settings.
  RunDiagnosticsOptions diagnostics;
};
/// Declares the scheme options: --rise, --t-change and --ramp-time (kGroupSchedule),
/// --haul-low (kGroupHaulLow), --allowable-current, the diagnostics, --stft-window
/// (kGroupMaps), --after-window (kGroupAfterWindow).
void declareScheme(OptionVisitor& v, SchemeFlags& f, unsigned groups);

/// Options of steady_cut besides the run's.
struct SteadyCutFlags {
  double settle = 0.2;  ///< --settle: statistics are taken after this time, s
  /// --orders, --current-signature and their settings (src/analysis/run_diagnostics.h).
  RunDiagnosticsOptions diagnostics;
};

/// Options of coordinated besides the scheme's.
struct CoordinatedFlags {
  double rate_rpm_s = 0;  ///< --rate: speed-reference rate, r/min/s (0: scheme 1's)
};

/// Options of closed_loop besides the scheme's, and a law given in code.
struct ClosedLoopFlags {
  std::string scheme = "1";   ///< --scheme: 1 (naive scheme 1), 2 (scheme 2), c (coordinated)
  double rate_rpm_s = 200;    ///< --rate: scheme 1's speed-reference rate, r/min/s
  double t_harden = 1.0;      ///< --t-harden: time the seam hardens, s
  double sigma_soft_MPa = 0;  ///< --sigma-soft: soft seam tensile strength, MPa (0: model's)
  double sigma_hard_MPa = 0;  ///< --sigma-hard: hard seam tensile strength, MPa (0: model's)
  /// A supervisory law that replaces --scheme (Supervisor::Custom; summary.json
  /// "closed_loop" "scheme" is "custom"); null: --scheme decides. Not an option: code only.
  SupervisorLawFunction custom_law;
  double custom_period = 1e-3;  ///< period of custom_law, s (code only)
};

/// steady_cut: the drive train cutting at the model's operating point.
struct SteadyCutOptions {
  static constexpr const char* kName = "steady_cut";  ///< executable and Python function
  /// The first line of --help.
  static constexpr const char* kTitle =
      "steady_cut: the drive train cutting at the model's operating point";
  /// Its groups: no figures, no scheme.
  static constexpr unsigned kGroups = kGroupDrive | kGroupVideo | kGroupCurrentSignature;
  CommonOptions run = runDefaults(kName, 1.0, kGroups);  ///< the run's options
  SteadyCutFlags steady;                                 ///< --settle, the diagnostics
};

/// What an executable of a run in time is besides its options' types.
struct RunScenario {
  const char* name;   ///< the executable's and the Python function's
  const char* title;  ///< the first line of its --help
  double duration;    ///< default --duration, s
  unsigned groups;    ///< the option groups it honours (OptionGroup bits)
};

/// The options of a scheme executable `S`: the run's and the scheme's, in S's groups.
template <const RunScenario& S>
struct SchemeOptions {
  static constexpr const char* kName = S.name;    ///< executable and Python function
  static constexpr const char* kTitle = S.title;  ///< the first line of --help
  static constexpr unsigned kGroups = S.groups;   ///< its groups
  CommonOptions run = runDefaults(S.name, S.duration, S.groups);  ///< the run's options
  SchemeFlags scheme;                                             ///< the scheme's
};

/// scheme1: the paper's scheme 1 (no reduced haul speed).
inline constexpr RunScenario kScheme1{
    "scheme1", "scheme1: raise the drum speed at constant haul speed (Liu, Qin & Liao 2017)", 6.0,
    kSchemeGroups & ~kGroupHaulLow};
/// scheme2: the paper's scheme 2.
inline constexpr RunScenario kScheme2{
    "scheme2", "scheme2: haul down, drum speed up, haul back (Liu, Qin & Liao 2017)", 6.0,
    kSchemeGroups};
/// coordinated: drum and haul speed adjusted together (no reduced haul speed of its own).
inline constexpr RunScenario kCoordinated{
    "coordinated", "coordinated: drum and haul speed adjusted together (beyond the paper)", 6.0,
    kSchemeGroups & ~kGroupHaulLow};
/// closed_loop: the seam hardens and a supervisor reacts (no schedule: --t-harden starts it).
inline constexpr RunScenario kClosedLoop{
    "closed_loop", "closed_loop: the seam hardens and a current-feedback controller reacts", 6.0,
    kSchemeGroups & ~(kGroupSchedule | kGroupHaulLow)};

/// The options of scheme1.
using Scheme1Options = SchemeOptions<kScheme1>;
/// The options of scheme2.
using Scheme2Options = SchemeOptions<kScheme2>;
/// The options of coordinated: the scheme's and --rate.
struct CoordinatedOptions : SchemeOptions<kCoordinated> {
  CoordinatedFlags coordinated;  ///< --rate
};
/// The options of closed_loop: the scheme's, the seam and the supervisor.
struct ClosedLoopOptions : SchemeOptions<kClosedLoop> {
  ClosedLoopFlags closed_loop;  ///< --scheme, --rate, the seam
};

/// Declares the options of a scheme executable: the run's and the scheme's, in its groups.
template <const RunScenario& S>
void declare(OptionVisitor& v, SchemeOptions<S>& o) {
  declareRun(v, o.run, S.groups);
  declareScheme(v, o.scheme, S.groups);
}
/// Checks a scheme executable's options once all are known (checkRunOptions()).
template <const RunScenario& S>
void checkOptions(const SchemeOptions<S>& o) {
  checkRunOptions(o.run);
}
/// Declares steady_cut's options.
void declare(OptionVisitor& v, SteadyCutOptions& o);
/// Declares coordinated's options: the scheme's, then --rate.
void declare(OptionVisitor& v, CoordinatedOptions& o);
/// Declares closed_loop's options: the scheme's, then --scheme, --rate and the seam.
void declare(OptionVisitor& v, ClosedLoopOptions& o);
/// Checks steady_cut's options once all are known (checkRunOptions()).
void checkOptions(const SteadyCutOptions& o);

}  // namespace shearer
