// motor_bench: the induction motor of a model file alone on a load (README.md), for checking
// a motor parameter set: a direct-on-line start or a DTC run, the load constant, linear or
// quadratic in speed, extra inertia on the rotor. Its options and its program.
//
// The bench is its own small Simbody system, built by MotorBench (system/motor_bench.h); its
// run, the columns of timeseries.csv, the key figures, summary.json and the printed report
// are in sim/motor_bench_run.h. Motor and drive data come from --model; the options given
// override them.
#pragma once

#include <set>
#include <string>

#include "app/option.h"
#include "runtime/data_path.h"
#include "sim/motor_bench_run.h"

namespace shearer {

/// The options of motor_bench as given (units as on the command line); one that is not
/// given leaves the model's value.
struct MotorBenchOptions {
  static constexpr const char* kName = "motor_bench";  ///< the executable
  /// The first line of --help.
  static constexpr const char* kTitle =
      "motor_bench: the model's induction motor alone on a load, DOL or DTC";
  MotorBenchOptions();                 ///< the model file and output folder defaults
  MotorBenchRunOptions run;            ///< --model, --out, --duration, --output-rate, --seed
  double R_s = 0, R_r = 0;             ///< --Rs, --Rr, ohm
  double L_ls = 0, L_lr = 0, L_m = 0;  ///< --Lls, --Llr, --Lm, H
  int poles = 0;                       ///< --poles: number of poles, 2 p
  double J = 0;                        ///< --J: rotor inertia, kg m^2
  std::string supply;                  ///< --supply dol|dtc
  double v_line = 0;                   ///< --v-line: V RMS line-line
  double frequency = 0;                ///< --frequency, Hz
  std::string connection;              ///< --connection star|delta
  double switch_on = 0;                ///< --switch-on, s
  double speed_ref = 0;                ///< --speed-ref, r/min
  double ramp = 0;                     ///< --ramp, r/min/s
  std::string load = "none";           ///< --load none|constant|linear|quadratic
  double load_torque = 0;              ///< --load-torque, N m
  double load_speed = 0;               ///< --load-speed, r/min
  double load_inertia = 0;             ///< --load-inertia, kg m^2
  std::set<std::string> given;         ///< the flags given ("--Rs"), set by afterParse()
};

/// Declares motor_bench's options.
void declare(OptionVisitor& v, MotorBenchOptions& o);
/// Checks motor_bench's options once all are known (nothing to check).
void checkOptions(const MotorBenchOptions& o);
/// Records which flags the command line gave (MotorBenchOptions::given).
void afterParse(MotorBenchOptions& o, const CLI::App& app);

/// The motor_bench executable once its options are parsed: the bench run, summary.json and
/// the printed report. Returns the exit code; a flag of the other supply is refused.
int motorBenchProgram(const MotorBenchOptions& o);

}  // namespace shearer
