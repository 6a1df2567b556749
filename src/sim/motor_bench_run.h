// A run of the motor bench (system/motor_bench.h; README.md, motor_bench): its
// timeseries.csv columns, the run streaming them with the statistics the key figures need,
// the key figures, summary.json and the short printed report. scenarios/motor_bench.cpp
// maps its flags onto these.
//
// timeseries.csv, one row per output sample:
//   time_s, n_m_rpm (rotor speed), T_e_Nm (electromagnetic torque on the rotor),
//   T_load_Nm (load torque, positive when it opposes positive rotation),
//   i_a_A, i_b_A, i_c_A (WINDING currents, the machine model's phase currents),
//   i_line_a_A, i_line_b_A, i_line_c_A (LINE currents: equal to the winding currents in
//     star and under the inverter; winding a minus winding c etc. in delta),
//   i_s_peak_A (stator current space-vector magnitude = winding current peak),
//   i_rms_A (filtered RMS of winding current a, docs/theory.md section 6),
//   psi_s_Wb (true stator flux),
//   P_in_W (electrical input), P_cu_W (copper loss), P_mech_W (T_e w_m),
//   and with the DTC: psi_est_Wb (estimator), T_est_Nm, T_ref_Nm, sector (1..6),
//   S_a, S_b, S_c (held switch states), n_ref_rpm (rate-limited speed reference),
//   f_s_Hz (estimated stator frequency).
// summary.json: the resolved scenario and motor data, how the run ended, and the key
// figures (motorBenchSummary).
#pragma once

#include <Simbody.h>

#include <array>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/recorder.h"
#include "sim/simulation.h"
#include "system/motor_bench.h"

namespace shearer {

/// How one bench run is run and recorded.
struct MotorBenchRunOptions {
  std::string model_path;       ///< the model file the spec was resolved from (summary only)
  std::string out;              ///< output folder (timeseries.csv, summary.json)
  double duration = 2.0;        ///< simulated time, s
  double output_rate = 25000;   ///< output rows per simulated second, Hz
  unsigned long long seed = 1;  ///< recorded only: the bench has no random process
  bool progress = false;        ///< progress lines on stderr
  /// "csv" (timeseries.csv) or "hdf5" (timeseries.h5 with the summary attached).
  std::string format = "csv";
};

/// The columns of the bench's timeseries.csv (names and units in the file comment above):
/// the motor columns for either supply, then the DTC columns on the inverter. The bench
/// must outlive them.
std::vector<Column> motorBenchColumns(const MotorBench& bench);

/// The key figures of a bench run. NaN marks a figure that does not exist for the run.
struct MotorBenchFigures {
  double w_final = 0;      ///< rotor speed at the end, rad/s
  double i_rms_final = 0;  ///< filtered RMS winding current at the end, A
  ColumnStats i_peak;      ///< |i_s| (winding current peak) over the whole run, A
  ColumnStats torque;      ///< T_e over the whole run, N m
  /// Time from which |n| stays at or above 95 % of the final |n|, s (NaN: stalled).
  double t95 = 0;
  double t95_resolution = 0;  ///< time resolution of t95 (the history's sample spacing), s
  double peak_ratio = 0;      ///< peak |i_s| over the rated peak current sqrt(2) I_rated, 1
  double t_window = 0;        ///< start of the steady window (the last quarter), s
  ColumnStats n_window;       ///< rotor speed over the steady window, r/min
  ColumnStats T_window;       ///< T_e over the steady window, N m
  ColumnStats i_rms_window;   ///< filtered RMS winding current over the steady window, A
  ColumnStats psi_window;     ///< true stator flux over the steady window, Wb
  /// RMS fluctuation of T_e over |mean T_e| in the steady window, 1 (NaN near no load).
  double ripple = 0;
  double E_in = 0;      ///< electrical energy in, J
  double E_cu = 0;      ///< copper loss energy, J
  double W_mag = 0;     ///< magnetic energy stored at the end, J
  double KE = 0;        ///< kinetic energy of rotor and load inertia at the end, J
  double W_load = 0;    ///< energy the load absorbed, J
  double residual = 0;  ///< E_in - E_cu - W_mag - KE - W_load, J
  /// DTC: mean switching frequency per leg over the run, Hz (NaN direct on line).
  double f_sw_mean = 0;
  std::array<double, 3> f_sw_leg{};  ///< DTC: switching frequency of each leg, Hz
  double f_sw_window = 0;            ///< DTC: mean switching frequency in the window, Hz
  /// The energy residual over |E_in|, 1 (0 when no energy went in; NaN when the energies
  /// are not given).
  double residualFraction() const;
};

/// A finished bench run.
struct MotorBenchRun {
  RunResult result;  ///< how the run ended
  double cpu_s = 0;  ///< CPU time of the run loop, s
  long rows = 0;     ///< rows written to timeseries.csv
  /// Time of the last row written, s (NaN: none). A run a guard stopped reports the final
  /// values of this row: the state it stopped at is not trusted, and gives no row.
  double t_last_row = std::numeric_limits<double>::quiet_NaN();
  SimTK::State state;         ///< the state the run ended in
  MotorBenchFigures figures;  ///< the key figures
};

/// Runs `bench` from its start state (MotorBench::makeState) to o.duration with the fixed
/// RK3 step of its spec, streaming o.out/timeseries.csv (the folder is created) and
/// collecting the key figures. Stops early on SIGINT/SIGTERM, or on the guards, checked every
/// step: a non-finite state (checkFiniteState of src/sim/guards.h), a row with a non-finite
/// value, or a runaway (|w_m| above twice the spec's largest speed). A state a guard stops at
/// gives no row. Writes no summary.
MotorBenchRun runMotorBench(MotorBench& bench, const MotorBenchRunOptions& o);

/// The content of summary.json: "software", "scenario", "motor", "drive" (inverter or grid
/// data), "load", "run" and "results" (the key figures, NaN as null; switching frequencies
/// on the inverter only). SI units, speeds in r/min, as the keys name them.
nlohmann::json motorBenchSummary(const MotorBenchSpec& spec, const MotorBenchRunOptions& o,
                                 const MotorBenchRun& run);

/// Writes `summary` to o.out/summary.json (two-space indented, a newline at the end).
void writeMotorBenchSummary(const nlohmann::json& summary, const MotorBenchRunOptions& o);

/// The short report printed after a run: a heading line (supply, model, load, how the run
/// ended, wall and CPU time), one line per key figure, and where the results are.
std::string motorBenchReport(const MotorBenchSpec& spec, const MotorBenchRunOptions& o,
                             const MotorBenchRun& run);

}  // namespace shearer
