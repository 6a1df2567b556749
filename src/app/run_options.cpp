#include "app/run_options.h"

#include <cstdlib>
#include <filesystem>

#include "analysis/scheme_metrics.h"
#include "runtime/data_path.h"
#include "scenario/scenario.h"
#include "sim/format.h"

namespace shearer {
namespace {
/// The output period may undercut the step by round-off of 1 / rate.
constexpr double kPeriodRel = 1e-9;
}  // namespace

CommonOptions runDefaults(const std::string& name, double duration, unsigned groups) {
  CommonOptions o;
  o.scenario = name;
  o.model_path = dataFile("models/shearer.urdf");
  o.out = "results/" + name;
  o.duration = duration;
  o.figures = (groups & kGroupFigures) != 0;
  return o;
}

OptionSpec modelOption() {
  return option("--model", "", "model file (URDF with shearer: extensions)").existingFile();
}

OptionSpec drumSpeedOption() {
  return option("--drum-speed", "r/min",
                "operating drum speed, r/min (default: the model's operating point)")
      .decimal()
      .range(1.0, 200.0)
      .noDefault();
}

OptionSpec formatOption() {
  return option("--format", "",
                "time series file: csv (timeseries.csv, 9 significant digits) or hdf5 "
                "(timeseries.h5: a dataset per column with its unit, the full doubles, the "
                "summary attached; docs/output_formats.md)")
      .oneOf(timeseriesFormats());
}

OptionSpec figuresOption() {
  return option("--no-figures", "", "do not draw the PNG figures");
}

void declareRun(OptionVisitor& v, CommonOptions& o, unsigned groups) {
  v.visit(o.model_path, modelOption());
  v.visit(o.out, option("--out", "", "output folder"));
  v.visit(o.duration, option("--duration", "s", "simulated time, s").decimal().range(1e-4, 600.0));
  v.visit(o.seed, option("--seed", "",
                         "seed of every random process (the load fluctuation of a model with "
                         "fluctuation > 0; without one the results do not depend on it)")
                      .whole());
  v.visit(o.output_rate, option("--output-rate", "Hz", "output rows per simulated second, Hz")
                             .decimal()
                             .range(1.0, 200000.0));
  v.visit(o.step, option("--step", "s", "fixed integrator step, s").decimal().range(1e-7, 1e-4));
  v.visit(o.overspeed_rpm,
          option("--overspeed", "r/min",
                 "motor speed that stops the run, r/min (default: 1.3 x the larger of the "
                 "operating speed and the speed reference)")
              .decimal()
              .range(1.0, 1e5)
              .noDefault());
  v.visit(o.drum_speed_rpm, drumSpeedOption());
  v.visit(o.haul_speed_m_min,
          option("--haul-speed", "m/min",
                 "operating haul speed, m/min (default: the model's operating point)")
              .decimal()
              .range(0.01, 30.0)
              .noDefault());
  v.visit(o.integrator,
          option("--integrator", "",
                 "rk3, rk4 (classic), rkm (Runge-Kutta-Merson) or rk2 (src/sim/simulation.h)")
              .oneOf({"rk3", "rk4", "rkm", "rk2"}));
  v.visit(o.start, option("--start", "", "steady: consistent steady cutting; rest: from standstill")
                       .oneOf({"steady", "rest"}));
  v.visit(o.mesh_form, option("--mesh-form", "", "mesh force as generalized or spatial forces")
                           .oneOf({"generalized", "spatial"}));
  if (groups & kGroupDrive)
    v.visit(o.drive,
            option("--drive", "", "model: the drive the file declares; ideal: ideal speed source")
                .oneOf({"model", "ideal"}));
  v.visit(o.rhs, option("--rhs", "",
                        "operator: derivatives from the force elements and a constant M^-1, no "
                        "kinematics (Simbody's operators after realize(Velocity) for --mesh-form "
                        "spatial); realize: from realize(Acceleration) (the same numbers, slower)")
                     .oneOf({"operator", "realize"}));
  v.visit(o.format, formatOption());
  v.visit(o.progress, option("--no-progress", "", "no progress lines (the results do not change)")
                          .resultsUnchanged());
  if (groups & kGroupFigures) v.visit(o.figures, figuresOption());
  if (groups & kGroupVideo) v.extension();
}

void checkRunOptions(const RunOptions& o) {
  if (o.step * o.output_rate > 1.0 + kPeriodRel)
    throw CLI::ValidationError(
        "--output-rate",
        shortNumber(o.output_rate) + " Hz gives rows closer than the step " + shortNumber(o.step) +
            " s, expected at most 1 / --step = " + shortNumber(1.0 / o.step) + " Hz");
  checkOutFolder(o.out);
}

void checkOutFolder(const std::string& out) {
  if (out.empty()) throw CLI::ValidationError("--out", "empty, expected a folder name");
  std::error_code ec;
  if (std::filesystem::exists(out, ec) && !std::filesystem::is_directory(out, ec))
    throw CLI::ValidationError("--out", "'" + out + "' is a file, expected a folder");
}

void declareDiagnostics(OptionVisitor& v, RunDiagnosticsOptions& d, unsigned groups) {
  if (groups & kGroupOrdersAlways)
    v.visit(d.order_shaft, option("--orders", "",
                                  "shaft whose angle the order tracking of --order-signal "
                                  "follows: drum or motor (order_spectrum.csv, order_map.csv)")
                               .oneOf({"drum", "motor"}));
  else
    v.visit(d.order_shaft,
            option("--orders", "",
                   "order tracking of --order-signal at the angle of this shaft (drum or "
                   "motor): order_spectrum.csv, order_map.csv")
                .oneOf({"drum", "motor"})
                .noDefault());
  v.visit(d.order_signal,
          option("--order-signal", "",
                 "column resampled at the shaft angle (a column of timeseries.csv)"));
  v.visit(d.samples_per_rev,
          option("--order-samples", "", "samples per shaft revolution of the order tracking")
              .range(4, 1 << 16));
  v.visit(d.frame_revs, option("--order-frame", "rev", "revolutions per frame of the order map")
                            .decimal()
                            .range(0.01, 1e6));
  if (groups & kGroupCurrentSignature)
    v.visit(d.current, option("--current-signature", "",
                              "stator-current spectrum around the supply line and its "
                              "sidebands at the planetary stage's frequencies: "
                              "current_spectrum.csv"));
}

void declareScheme(OptionVisitor& v, SchemeFlags& f, unsigned groups) {
  v.visit(
      f.rise_pct,
      option("--rise", "%", "motor (drum) speed rise, % of the operating speed").range(0.0, 50.0));
  if (groups & kGroupSchedule) {
    v.visit(f.t_change, option("--t-change", "s", "start of the scheme, s").range(0.0, 600.0));
    v.visit(f.ramp_s, option("--ramp-time", "s", "duration of each ramp, s").range(0.01, 60.0));
  }
  if (groups & kGroupHaulLow)
    v.visit(f.haul_low,
            option("--haul-low", "m/min",
                   "reduced haul speed of scheme 2, m/min (0: 2/3 of the operating haul speed)")
                .range(0.0, 30.0));
  v.visit(f.I_allow, option("--allowable-current", "A",
                            "allowable filtered RMS current, A (0: the motor's rated current)")
                         .range(0.0, 1e5));
  declareDiagnostics(v, f.diagnostics, groups);
  if (groups & kGroupMaps)
    v.visit(f.stft_window,
            option("--stft-window", "s", "window of the 0-8000 Hz map, s").range(1e-3, 1.0));
  if (groups & kGroupAfterWindow)
    v.visit(f.after_window_s,
            option("--after-window", "s",
                   "length of the \"after\" window, s: the steady figures after the change "
                   "(i_rms, load, mesh force, speeds) and the current signature are taken over "
                   "the run's last seconds, from " +
                       shortNumber(kAfterSettleS) + " s after the change at the earliest")
                .decimal()
                .range(0.01, 600.0));
}

void declare(OptionVisitor& v, SteadyCutOptions& o) {
  declareRun(v, o.run, SteadyCutOptions::kGroups);
  v.visit(o.steady.settle, option("--settle", "s", "statistics are taken after this time, s")
                               .decimal()
                               .range(0.0, 600.0));
  declareDiagnostics(v, o.steady.diagnostics, SteadyCutOptions::kGroups);
}

void declare(OptionVisitor& v, CoordinatedOptions& o) {
  declare(v, static_cast<SchemeOptions<kCoordinated>&>(o));
  v.visit(o.coordinated.rate_rpm_s,
          option("--rate", "r/min/s", "speed-reference rate, r/min/s (0: scheme 1's)")
              .range(0.0, 5000.0));
}

void declare(OptionVisitor& v, ClosedLoopOptions& o) {
  declare(v, static_cast<SchemeOptions<kClosedLoop>&>(o));
  ClosedLoopFlags& c = o.closed_loop;
  v.visit(c.scheme, option("--scheme", "", "1: naive scheme 1, 2: scheme 2, c: coordinated")
                        .oneOf({"1", "2", "c"}));
  v.visit(c.rate_rpm_s,
          option("--rate", "r/min/s", "scheme 1: speed-reference rate while i_rms is high, r/min/s")
              .range(1.0, 5000.0));
  // The seam change is the closed loop's start: after the start-up transient, like a
  // scheme's --t-change, which the closed loop does not take.
  const double t_settle = Scenario{}.t_settle;
  v.visit(c.t_harden, option("--t-harden", "s", "time the seam hardens, s (after the start-up)")
                          .range(0.0, 600.0)
                          .check([t_settle](const std::string& text) -> std::string {
                            if (std::strtod(text.c_str(), nullptr) > t_settle) return {};
                            return text + " s lies inside the start-up transient, which ends at " +
                                   formatFixed(t_settle, 2) + " s; give a later --t-harden";
                          }));
  v.visit(c.sigma_soft_MPa,
          option("--sigma-soft", "MPa",
                 "tensile strength of the soft seam cut before --t-harden, MPa (0: the model's)")
              .range(0.0, 100.0));
  v.visit(c.sigma_hard_MPa,
          option("--sigma-hard", "MPa",
                 "tensile strength of the hard seam cut from --t-harden on, MPa (0: the model's)")
              .range(0.0, 100.0));
}

void checkOptions(const SteadyCutOptions& o) {
  checkRunOptions(o.run);
}
}  // namespace shearer
