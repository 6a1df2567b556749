#include "app/motor_bench_app.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "app/run_options.h"
#include "forces/constants.h"
#include "model/model_io.h"
#include "sim/output_folder.h"
#include "system/motor_bench.h"

namespace shearer {

MotorBenchOptions::MotorBenchOptions() {
  run.model_path = dataFile("models/shearer.urdf");
  run.out = "results/motor_bench";
}

void declare(OptionVisitor& v, MotorBenchOptions& f) {
  // A number checked against [lo, hi], in its unit; no default shown (the model's).
  auto num = [](const char* name, const char* unit, const char* what, double lo, double hi) {
    return option(name, unit, what).decimal().range(lo, hi).noDefault();
  };
  v.visit(
      f.run.model_path,
      option("--model", "", "model file: motor and drive data are taken from it").existingFile());
  v.visit(f.R_s, num("--Rs", "ohm", "stator resistance, ohm (default: the model's)", 0.0, 1e3));
  v.visit(f.R_r, num("--Rr", "ohm", "rotor resistance referred to the stator, ohm", 0.0, 1e3));
  v.visit(f.L_ls, num("--Lls", "H", "stator leakage inductance, H", 0.0, 10.0));
  v.visit(f.L_lr,
          num("--Llr", "H", "rotor leakage inductance referred to the stator, H", 0.0, 10.0));
  v.visit(f.L_m, num("--Lm", "H", "magnetizing inductance, H", 0.0, 10.0));
  v.visit(f.poles,
          option("--poles", "", "number of poles, 2 p (even; the default motor has 4, p = 2)")
              .range(0, 200)
              .noDefault());
  v.visit(f.J, num("--J", "kg m^2", "rotor inertia J_m, kg m^2 (default: the model's motor body)",
                   0.0, 1e5));
  v.visit(f.supply, option("--supply", "",
                           "dol: grid, direct on line; dtc: DTC inverter (default: the model's "
                           "drive, dtc for an ideal drive)")
                        .oneOf({"dol", "dtc"})
                        .noDefault());
  v.visit(f.v_line, num("--v-line", "V", "DOL: RMS line-line voltage, V", 1.0, 1e5));
  v.visit(f.frequency, num("--frequency", "Hz", "DOL: frequency, Hz", 1.0, 400.0));
  v.visit(
      f.connection,
      option("--connection", "", "DOL: winding connection").oneOf({"star", "delta"}).noDefault());
  v.visit(
      f.switch_on,
      num("--switch-on", "s",
          "switch-on time, s. DOL: the grid is connected then; DTC: the inverter magnetizes and "
          "holds standstill from t = 0 and the speed reference steps to --speed-ref then",
          0.0, 600.0));
  v.visit(f.speed_ref, num("--speed-ref", "r/min",
                           "DTC: speed reference, r/min (default: the model's operating point)",
                           -20000.0, 20000.0));
  v.visit(f.ramp,
          num("--ramp", "r/min/s",
              "DTC: speed-reference rate limit, r/min/s (default: the model's)", 1e-3, 1e7));
  v.visit(f.load, option("--load", "",
                         "load torque T_L (n / n_L)^k resisting rotation, k = 0, 1, 2 for "
                         "constant, linear, quadratic")
                      .oneOf({"none", "constant", "linear", "quadratic"}));
  v.visit(f.load_torque, num("--load-torque", "N m",
                             "T_L, N m (default: P_rated over the synchronous speed)", 0.0, 1e7));
  v.visit(f.load_speed,
          num("--load-speed", "r/min",
              "n_L, r/min (default: the model's operating-point motor speed)", 1e-3, 1e5));
  v.visit(f.load_inertia, option("--load-inertia", "kg m^2", "extra inertia on the rotor, kg m^2")
                              .decimal()
                              .range(0.0, 1e5));
  v.visit(f.run.duration,
          option("--duration", "s", "simulated time, s").decimal().range(1e-3, 600.0));
  v.visit(f.run.output_rate, option("--output-rate", "Hz", "output rows per simulated second, Hz")
                                 .decimal()
                                 .range(1.0, 200000.0));
  v.visit(f.run.out, option("--out", "", "output folder"));
  v.visit(f.run.format, formatOption());
  v.visit(f.run.seed, option("--seed", "",
                             "seed (the bench has no random process: recorded only, the results do "
                             "not depend on it)")
                          .whole()
                          .resultsUnchanged());
}

void checkOptions(const MotorBenchOptions&) {}

void afterParse(MotorBenchOptions& o, const CLI::App& app) {
  for (const CLI::Option* opt : app.get_options())
    if (opt->count() > 0) o.given.insert(opt->get_name(false, true));
}

namespace {

/// Whether flag `name` was given on the command line.
bool given(const MotorBenchOptions& o, const char* name) {
  return o.given.count(name) > 0;
}

/// Flags that belong to the other supply are refused rather than silently ignored.
void rejectForeignFlags(const MotorBenchOptions& f, bool dtc) {
  const std::vector<const char*> dol_only = {"--v-line", "--frequency", "--connection"};
  const std::vector<const char*> dtc_only = {"--speed-ref", "--ramp"};
  for (const char* name : dtc ? dol_only : dtc_only)
    if (given(f, name))
      throw std::invalid_argument(std::string(name) + " applies to --supply " +
                                  (dtc ? "dol" : "dtc") + " only");
}

/// The bench overrides the given flags make (r/min converted to rad/s).
MotorBenchOverrides overridesOf(const MotorBenchOptions& f) {
  MotorBenchOverrides o;
  auto take = [&f](const char* name, std::optional<double>& to, double v) {
    if (given(f, name)) to = v;
  };
  take("--Rs", o.R_s, f.R_s);
  take("--Rr", o.R_r, f.R_r);
  take("--Lls", o.L_ls, f.L_ls);
  take("--Llr", o.L_lr, f.L_lr);
  take("--Lm", o.L_m, f.L_m);
  if (given(f, "--poles")) o.poles = f.poles;
  take("--J", o.J_m, f.J);
  if (given(f, "--supply")) o.dtc = f.supply == "dtc";
  take("--v-line", o.V_line, f.v_line);
  take("--frequency", o.f_grid, f.frequency);
  if (given(f, "--connection"))
    o.connection = f.connection == "delta" ? WindingConnection::Delta : WindingConnection::Star;
  take("--switch-on", o.t_on, f.switch_on);
  take("--speed-ref", o.w_ref, f.speed_ref * kRadPerSPerRpm);
  take("--ramp", o.ramp_max, f.ramp * kRadPerSPerRpm);
  o.load = parseBenchLoadKind(f.load);
  take("--load-torque", o.T_L, f.load_torque);
  take("--load-speed", o.w_L, f.load_speed * kRadPerSPerRpm);
  o.J_load = f.load_inertia;
  return o;
}

}  // namespace

int motorBenchProgram(const MotorBenchOptions& options) {
  MotorBenchOptions f = options;
  // The output folder is this run's alone until it ends (src/sim/output_folder.h).
  OutputFolder folder(f.run.out, outputSetOf(MotorBenchOptions::kName));
  std::vector<std::string> warnings;
  const Model model = loadModel(f.run.model_path, &warnings);
  for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  const MotorBenchOverrides overrides = overridesOf(f);
  rejectForeignFlags(f, motorBenchUsesDtc(model, overrides));
  MotorBench bench(resolveMotorBench(model, overrides));
  f.run.progress = isatty(2) != 0;
  folder.prepare();
  const MotorBenchRun run = runMotorBench(bench, f.run);
  writeMotorBenchSummary(motorBenchSummary(bench.getSpec(), f.run, run), f.run);
  std::fputs(motorBenchReport(bench.getSpec(), f.run, run).c_str(), stdout);
  if (run.result.completed) return kExitCompleted;
  std::cerr << "motor_bench: run stopped at t = " << run.result.t_end
            << " s: " << run.result.ended_by << "\n";
  return kExitStopped;
}

}  // namespace shearer
