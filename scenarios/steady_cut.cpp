// steady_cut: the model at the operating point its file declares, cutting at constant
// motor and haul speed for --duration.
#include <cmath>
#include <iostream>

#include "analysis/run_diagnostics.h"
#include "forces/constants.h"
#include "scenario_common.h"

int main(int argc, char** argv) {
  using namespace shearer;
  CLI::App app{"steady_cut: the drive train cutting at the model's operating point"};
  CommonOptions o;
  addCommonFlags(app, o, "steady_cut", 1.0);
  double settle = 0.2;
  app.add_option("--settle", settle, "statistics are taken after this time, s")
      ->check(finiteNumber())
      ->check(CLI::Range(0.0, 600.0))
      ->capture_default_str();
  RunDiagnosticsOptions diag;
  addDiagnosticsFlags(app, diag);
  if (const int rc = parseOrExplain(app, argc, argv); rc >= 0) return rc;
  return guardedMain("steady_cut", [&] {
    ScenarioRun run = prepareRun(o);
    writeResolvedModel(run, o);
    // No traces in memory unless a diagnostic asks for them: memory stays flat however long
    // the run.
    const double stats_from = std::min(settle, 0.5 * o.duration);
    RecordedRun rec =
        runAndRecord(run, o, stats_from, {}, runDiagnosticsTraces(diag), {}, scenarioObservers(o));
    nlohmann::json j = summaryBase("steady_cut", o, run, rec);
    if (!runDiagnosticsTraces(diag).empty())
      j["diagnostics"] = writeRunDiagnostics(rec, run.model, diag, o.out, stats_from);
    j["operating_point"] = {{"n_m_rpm", run.model.op.w_m * 60 / (2 * kPi)},
                            {"v_q_m_min", run.model.op.v_q * 60},
                            {"seam", run.model.op.hard ? "hard" : "soft"},
                            {"M_d_goktan_Nm", run.train->calcOperatingLoad()}};
    writeSummary(j, o);
    const auto& st = j["statistics"];
    std::cout << "steady_cut on " << run.model.name << " (" << rec.result.ended_by << ", "
              << rec.result.t_end << " s simulated in " << rec.result.wall_s << " s)\n";
    for (const char* k : {"n_m_rpm", "n_d_rpm", "M_d_Nm", "T_cd_Nm", "T_sun_Nm", "F_sp1_N"})
      if (st.contains(k))
        std::cout << "  " << k << ": mean " << st[k]["mean"].get<double>() << ", rms fluct "
                  << st[k]["rms_fluct"].get<double>() << "\n";
    std::cout << "results in " << o.out << "/ (timeseries.csv, summary.json)\n";
    return exitCodeOf(rec);
  });
}
