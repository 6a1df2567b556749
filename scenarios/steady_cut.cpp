// steady_cut: the model at the operating point its file declares, cutting at constant
// motor and haul speed for --duration.
#include <iostream>

#include "scenario_common.h"
#include "sim/output_folder.h"

int main(int argc, char** argv) {
  using namespace shearer;
  CLI::App app{"steady_cut: the drive train cutting at the model's operating point"};
  CommonOptions o;
  addCommonFlags(app, o, "steady_cut", 1.0);
  SteadyCutFlags f;
  addSteadyCutFlags(app, f);
  if (const int rc = parseOrExplain(app, argc, argv); rc >= 0) return rc;
  return guardedMain("steady_cut", [&] {
    // The output folder is this run's alone until it ends (src/sim/output_folder.h).
    const OutputFolder folder(o.out, outputSetOf("steady_cut"));
    const nlohmann::json j = runSteadyCut(o, f);
    const auto& r = j["run"];
    const auto& st = j["statistics"];
    std::cout << "steady_cut on " << j["model"]["name"].get<std::string>() << " ("
              << r["ended_by"].get<std::string>() << ", " << r["t_end_s"].get<double>()
              << " s simulated in " << r["wall_s"].get<double>() << " s)\n";
    for (const char* k : {"n_m_rpm", "n_d_rpm", "M_d_Nm", "T_cd_Nm", "T_sun_Nm", "F_sp1_N"})
      if (st.contains(k) && st[k]["mean"].is_number())
        std::cout << "  " << k << ": mean " << st[k]["mean"].get<double>() << ", rms fluct "
                  << st[k]["rms_fluct"].get<double>() << "\n";
      else if (st.contains(k))
        std::cout << "  " << k << ": no data (" << st[k]["why"].get<std::string>() << ")\n";
    std::cout << "results in " << o.out << "/ (timeseries.csv, summary.json)\n";
    return r["completed"].get<bool>() ? kExitCompleted : kExitStopped;
  });
}
