// motor_bench: the induction motor of a model file alone on a load (README.md), for checking
// a motor parameter set: a direct-on-line start or a DTC run, the load constant, linear or
// quadratic in speed, extra inertia on the rotor.
//
// The bench is its own small Simbody system, built by MotorBench (system/motor_bench.h); its
// run, the columns of timeseries.csv, the key figures, summary.json and the printed report
// are in sim/motor_bench_run.h. Motor and drive data come from --model; the flags override
// them. This file holds the flags and maps them onto the bench.
#include "system/motor_bench.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "forces/constants.h"
#include "model/model_io.h"
#include "runtime/data_path.h"
#include "scenario_common.h"
#include "sim/motor_bench_run.h"
#include "sim/output_folder.h"

namespace shearer {
namespace {

/// The motor_bench flags as given (units as on the command line).
struct BenchFlags {
  BenchFlags() {
    run.model_path = dataFile("models/shearer.urdf");
    run.out = "results/motor_bench";
  }
  MotorBenchRunOptions run;            ///< --model, --out, --duration, --output-rate, --seed
  double R_s = 0, R_r = 0;             ///< ohm
  double L_ls = 0, L_lr = 0, L_m = 0;  ///< H
  int poles = 0;                       ///< number of poles, 2 p
  double J = 0;                        ///< rotor inertia, kg m^2
  std::string supply;                  ///< dol|dtc
  double v_line = 0;                   ///< V RMS line-line
  double frequency = 0;                ///< Hz
  std::string connection;              ///< star|delta
  double switch_on = 0;                ///< s
  double speed_ref = 0;                ///< r/min
  double ramp = 0;                     ///< r/min/s
  std::string load = "none";           ///< none|constant|linear|quadratic
  double load_torque = 0;              ///< N m
  double load_speed = 0;               ///< r/min
  double load_inertia = 0;             ///< kg m^2
};

/// Registers the motor_bench flags on `app`, bound to `f`.
void addFlags(CLI::App& app, BenchFlags& f) {
  // A number flag checked against [lo, hi].
  auto num = [&app](const char* name, auto& to, const char* what, double lo, double hi) {
    return app.add_option(name, to, what)->check(finiteNumber())->check(CLI::Range(lo, hi));
  };
  app.add_option("--model", f.run.model_path, "model file: motor and drive data are taken from it")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  num("--Rs", f.R_s, "stator resistance, ohm (default: the model's)", 0.0, 1e3);
  num("--Rr", f.R_r, "rotor resistance referred to the stator, ohm", 0.0, 1e3);
  num("--Lls", f.L_ls, "stator leakage inductance, H", 0.0, 10.0);
  num("--Llr", f.L_lr, "rotor leakage inductance referred to the stator, H", 0.0, 10.0);
  num("--Lm", f.L_m, "magnetizing inductance, H", 0.0, 10.0);
  app.add_option("--poles", f.poles, "number of poles, 2 p (even; the default motor has 4, p = 2)")
      ->check(CLI::Range(0, 200));
  num("--J", f.J, "rotor inertia J_m, kg m^2 (default: the model's motor body)", 0.0, 1e5);
  app.add_option("--supply", f.supply,
                 "dol: grid, direct on line; dtc: DTC inverter (default: the model's "
                 "drive, dtc for an ideal drive)")
      ->check(CLI::IsMember({"dol", "dtc"}));
  num("--v-line", f.v_line, "DOL: RMS line-line voltage, V", 1.0, 1e5);
  num("--frequency", f.frequency, "DOL: frequency, Hz", 1.0, 400.0);
  app.add_option("--connection", f.connection, "DOL: winding connection")
      ->check(CLI::IsMember({"star", "delta"}));
  num("--switch-on", f.switch_on,
      "switch-on time, s. DOL: the grid is connected then; DTC: the inverter magnetizes and "
      "holds standstill from t = 0 and the speed reference steps to --speed-ref then",
      0.0, 600.0);
  num("--speed-ref", f.speed_ref,
      "DTC: speed reference, r/min (default: the model's operating point)", -20000.0, 20000.0);
  num("--ramp", f.ramp, "DTC: speed-reference rate limit, r/min/s (default: the model's)", 1e-3,
      1e7);
  app.add_option("--load", f.load,
                 "load torque T_L (n / n_L)^k resisting rotation, k = 0, 1, 2 for "
                 "constant, linear, quadratic")
      ->check(CLI::IsMember({"none", "constant", "linear", "quadratic"}))
      ->capture_default_str();
  num("--load-torque", f.load_torque, "T_L, N m (default: P_rated over the synchronous speed)", 0.0,
      1e7);
  num("--load-speed", f.load_speed, "n_L, r/min (default: the model's operating-point motor speed)",
      1e-3, 1e5);
  num("--load-inertia", f.load_inertia, "extra inertia on the rotor, kg m^2", 0.0, 1e5)
      ->capture_default_str();
  num("--duration", f.run.duration, "simulated time, s", 1e-3, 600.0)->capture_default_str();
  num("--output-rate", f.run.output_rate, "output rows per simulated second, Hz", 1.0, 200000.0)
      ->capture_default_str();
  app.add_option("--out", f.run.out, "output folder")->capture_default_str();
  app.add_option("--seed", f.run.seed,
                 "seed (the bench has no random process: recorded only, the results do not "
                 "depend on it)")
      ->check(wholeNumber())
      ->capture_default_str();
}

/// Whether flag `name` was given on the command line.
bool given(const CLI::App& app, const char* name) {
  return app.get_option(name)->count() > 0;
}

/// Flags that belong to the other supply are refused rather than silently ignored.
void rejectForeignFlags(const CLI::App& app, bool dtc) {
  const std::vector<const char*> dol_only = {"--v-line", "--frequency", "--connection"};
  const std::vector<const char*> dtc_only = {"--speed-ref", "--ramp"};
  for (const char* name : dtc ? dol_only : dtc_only)
    if (given(app, name))
      throw std::invalid_argument(std::string(name) + " applies to --supply " +
                                  (dtc ? "dol" : "dtc") + " only");
}

/// The bench overrides the given flags make (r/min converted to rad/s).
MotorBenchOverrides overridesOf(const CLI::App& app, const BenchFlags& f) {
  MotorBenchOverrides o;
  auto take = [&app](const char* name, std::optional<double>& to, double v) {
    if (given(app, name)) to = v;
  };
  take("--Rs", o.R_s, f.R_s);
  take("--Rr", o.R_r, f.R_r);
  take("--Lls", o.L_ls, f.L_ls);
  take("--Llr", o.L_lr, f.L_lr);
  take("--Lm", o.L_m, f.L_m);
  if (given(app, "--poles")) o.poles = f.poles;
  take("--J", o.J_m, f.J);
  if (given(app, "--supply")) o.dtc = f.supply == "dtc";
  take("--v-line", o.V_line, f.v_line);
  take("--frequency", o.f_grid, f.frequency);
  if (given(app, "--connection"))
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
}  // namespace shearer

int main(int argc, char** argv) {
  using namespace shearer;
  CLI::App app{"motor_bench: the model's induction motor alone on a load, DOL or DTC"};
  BenchFlags f;
  addFlags(app, f);
  if (const int rc = shearer::parseOrExplain(app, argc, argv); rc >= 0) return rc;
  return guardedMain("motor_bench", [&] {
    // The output folder is this run's alone until it ends (src/sim/output_folder.h).
    OutputFolder folder(f.run.out, outputSetOf("motor_bench"));
    std::vector<std::string> warnings;
    const Model model = loadModel(f.run.model_path, &warnings);
    for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
    const MotorBenchOverrides overrides = overridesOf(app, f);
    rejectForeignFlags(app, motorBenchUsesDtc(model, overrides));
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
  });
}
