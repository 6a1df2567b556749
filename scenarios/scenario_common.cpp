#include "scenario_common.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "model/model_io.h"

namespace shearer {
namespace {
constexpr double kRadPerSToRpm = 60.0 / (2.0 * M_PI);
}

void addCommonFlags(CLI::App& app, CommonOptions& o, const std::string& name,
                    double default_duration) {
  o.model_path = std::string(SHEARER_SOURCE_DIR) + "/models/shearer.urdf";
  o.out = "results/" + name;
  o.duration = default_duration;
  app.add_option("--model", o.model_path, "model file (URDF with shearer: extensions)")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--out", o.out, "output folder")->capture_default_str();
  app.add_option("--duration", o.duration, "simulated time, s")
      ->check(CLI::Range(1e-4, 600.0))
      ->capture_default_str();
  app.add_option("--seed", o.seed, "seed of every random process")->capture_default_str();
  app.add_option("--output-rate", o.output_rate, "output rows per simulated second, Hz")
      ->check(CLI::Range(1.0, 200000.0))
      ->capture_default_str();
  app.add_option("--step", o.step, "fixed integrator step, s")
      ->check(CLI::Range(1e-7, 1e-4))
      ->capture_default_str();
  app.add_option("--integrator", o.integrator, "rk3, rkm (Runge-Kutta-Merson) or rk2")
      ->check(CLI::IsMember({"rk3", "rkm", "rk2"}))
      ->capture_default_str();
  app.add_option("--start", o.start, "steady: consistent steady cutting; rest: from standstill")
      ->check(CLI::IsMember({"steady", "rest"}))
      ->capture_default_str();
  app.add_option("--mesh-form", o.mesh_form, "mesh force as generalized or spatial forces")
      ->check(CLI::IsMember({"generalized", "spatial"}))
      ->capture_default_str();
  app.add_option("--drive", o.drive,
                 "model: the drive the file declares; ideal: ideal speed source")
      ->check(CLI::IsMember({"model", "ideal"}))
      ->capture_default_str();
  app.add_flag("!--no-progress", o.progress, "no progress lines");
  app.add_flag("!--no-figures", o.figures, "do not draw the PNG figures");
}

ScenarioRun prepareRun(const CommonOptions& o, const std::function<void(DriveTrain&)>& attach) {
  ScenarioRun run;
  std::vector<std::string> warnings;
  run.model = loadModel(o.model_path, &warnings);
  for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  BuildOptions b;
  b.seed = o.seed;
  b.use_model_drive = o.drive == "model";
  if (o.drive == "ideal") b.use_model_drive = false;
  b.mesh_form = o.mesh_form == "spatial" ? MeshForceForm::Spatial : MeshForceForm::Generalized;
  run.train = std::make_unique<DriveTrain>(run.model, b);
  if (attach) attach(*run.train);
  run.state = run.train->makeState();
  if (o.start == "steady")
    run.train->setSteadyRolling(run.state, run.model.op.w_m);
  else
    run.train->setAtRest(run.state);
  return run;
}

std::vector<Column> standardColumns(const DriveTrain& t) {
  std::vector<Column> c;
  c.push_back({"time_s", [](const SimTK::State& s) { return s.getTime(); }});
  c.push_back({"n_m_rpm", [&t](const SimTK::State& s) { return t.motorSpeed(s) * kRadPerSToRpm; }});
  c.push_back({"n_d_rpm", [&t](const SimTK::State& s) { return t.drumSpeed(s) * kRadPerSToRpm; }});
  c.push_back({"n_ref_rpm",
               [&t](const SimTK::State& s) { return t.getSpeedReference(s) * kRadPerSToRpm; }});
  c.push_back({"T_e_Nm", [&t](const SimTK::State& s) { return t.motorTorque(s); }});
  c.push_back({"M_d_Nm", [&t](const SimTK::State& s) { return t.cuttingTorque(s); }});
  c.push_back({"T_cd_Nm", [&t](const SimTK::State& s) { return t.drumShaftTorque(s); }});
  c.push_back({"T_ms_Nm", [&t](const SimTK::State& s) { return t.inputShaftTorque(s); }});
  c.push_back({"T_sun_Nm", [&t](const SimTK::State& s) { return t.sunTorque(s); }});
  c.push_back({"T_ring_Nm", [&t](const SimTK::State& s) { return t.ringSupport().calcTorque(s); }});
  for (int n = 0; n < t.planets(); ++n) {
    const std::string k = std::to_string(n + 1);
    c.push_back({"F_sp" + k + "_N",
                 [&t, n](const SimTK::State& s) { return t.sunPlanetMesh(n).calcMeshForce(s); }});
  }
  for (int n = 0; n < t.planets(); ++n) {
    const std::string k = std::to_string(n + 1);
    c.push_back({"F_rp" + k + "_N",
                 [&t, n](const SimTK::State& s) { return t.ringPlanetMesh(n).calcMeshForce(s); }});
  }
  for (std::size_t j = 0; j < t.stageMeshes().size(); ++j) {
    const GearMesh* m = t.stageMeshes()[j];
    c.push_back({"F_stage" + std::to_string(j + 1) + "_N",
                 [m](const SimTK::State& s) { return m->calcMeshForce(s); }});
  }
  if (t.inductionMotor()) {
    c.push_back({"i_a_A", [&t](const SimTK::State& s) { return t.phaseCurrentA(s); }});
    c.push_back({"i_s_peak_A", [&t](const SimTK::State& s) { return t.statorCurrentPeak(s); }});
    c.push_back({"i_rms_A", [&t](const SimTK::State& s) { return t.rmsCurrent(s); }});
    c.push_back({"psi_s_Wb", [&t](const SimTK::State& s) { return t.statorFlux(s); }});
  }
  c.push_back({"v_q_m_min", [&t](const SimTK::State& s) { return t.getHaulSpeed(s) * 60.0; }});
  c.push_back({"h_mm", [&t](const SimTK::State& s) { return t.chipDepth(s) * 1e3; }});
  c.push_back({"alpha_d_rad_s2", [&t](const SimTK::State& s) { return t.drumAcceleration(s); }});
  return c;
}

const ColumnStats& RecordedRun::at(const std::string& window, const std::string& name) const {
  for (std::size_t w = 0; w < windows.size(); ++w) {
    if (windows[w].name != window) continue;
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return window_stats[w][i];
  }
  throw std::out_of_range("no statistics for " + name + " in window " + window);
}

RecordedRun runAndRecord(ScenarioRun& run, const CommonOptions& o, double stats_from,
                         const std::vector<StatsWindow>& windows) {
  std::filesystem::create_directories(o.out);
  RecordedRun rec;
  rec.windows = windows;
  rec.csv_path = o.out + "/timeseries.csv";
  CsvRecorder csv(rec.csv_path, standardColumns(*run.train));
  std::vector<RunningStats> acc(csv.columns().size());
  std::vector<std::vector<RunningStats>> wacc(windows.size(),
                                              std::vector<RunningStats>(csv.columns().size()));
  const int c_alpha = csv.find("alpha_d_rad_s2"), c_irms = csv.find("i_rms_A");
  const int c_nref = csv.find("n_ref_rpm"), c_nm = csv.find("n_m_rpm");
  SimTK::MultibodySystem& sys = run.train->system();
  RunHooks hooks;
  hooks.output_period = 1.0 / o.output_rate;
  hooks.progress = o.progress;
  hooks.output = [&](const SimTK::State& s) {
    sys.realize(s, SimTK::Stage::Acceleration);
    csv.write(s);
    const double t = s.getTime();
    const std::vector<double>& row = csv.lastRow();
    if (t >= stats_from)
      for (std::size_t i = 0; i < acc.size(); ++i) acc[i].add(t, row[i]);
    for (std::size_t w = 0; w < windows.size(); ++w)
      if (t >= windows[w].t0 && t <= windows[w].t1)
        for (std::size_t i = 0; i < row.size(); ++i) wacc[w][i].add(t, row[i]);
    rec.t.push_back(t);
    rec.alpha_d.push_back(row[c_alpha]);
    rec.i_rms.push_back(c_irms >= 0 ? row[c_irms] : std::nan(""));
    rec.n_ref.push_back(row[c_nref]);
    rec.n_m.push_back(row[c_nm]);
  };
  hooks.guard = [](const SimTK::State& s) -> std::string {
    for (int i = 0; i < s.getNY(); ++i)
      if (!std::isfinite(s.getY()[i]))
        return "non-finite state at t = " + std::to_string(s.getTime()) + " s";
    return {};
  };
  installStopSignalHandlers();
  rec.result = simulate(sys, run.train->monitor(), run.state, o.duration,
                        IntegratorSettings{o.integrator, o.step}, hooks);
  csv.flush();
  for (std::size_t i = 0; i < acc.size(); ++i) {
    rec.names.push_back(csv.columns()[i].name);
    rec.stats.push_back(acc[i].get());
  }
  for (const auto& w : wacc) {
    rec.window_stats.emplace_back();
    for (const auto& a : w) rec.window_stats.back().push_back(a.get());
  }
  return rec;
}

nlohmann::json summaryBase(const std::string& scenario, const CommonOptions& o,
                           const ScenarioRun& run, const RecordedRun& rec) {
  nlohmann::json j;
  j["software"] = {{"name", "shearer-sim"}, {"version", SHEARER_VERSION}};
  j["scenario"] = {{"name", scenario},
                   {"model", o.model_path},
                   {"duration_s", o.duration},
                   {"seed", o.seed},
                   {"output_rate_Hz", o.output_rate},
                   {"step_s", o.step},
                   {"integrator", o.integrator},
                   {"start", o.start},
                   {"mesh_form", o.mesh_form}};
  j["model"] = {{"name", run.model.name},
                {"planets", run.model.planetary.N},
                {"total_ratio", totalRatio(run.model)},
                {"resolved_file", "model_resolved.urdf"}};
  j["run"] = {{"ended_by", rec.result.ended_by},
              {"completed", rec.result.completed},
              {"t_end_s", rec.result.t_end},
              {"wall_s", rec.result.wall_s},
              {"wall_per_sim_s", rec.result.t_end > 0 ? rec.result.wall_s / rec.result.t_end : 0},
              {"steps", rec.result.steps},
              {"realizations", rec.result.realizations},
              {"timeseries", "timeseries.csv"}};
  nlohmann::json st;
  for (std::size_t i = 0; i < rec.names.size(); ++i) {
    const ColumnStats& c = rec.stats[i];
    st[rec.names[i]] = {{"mean", c.mean}, {"rms_fluct", c.rms_fluct}, {"min", c.min},
                        {"max", c.max},   {"t_min", c.t_min},         {"t_max", c.t_max}};
  }
  j["statistics"] = st;
  return j;
}

void writeResolvedModel(const ScenarioRun& run, const CommonOptions& o) {
  std::filesystem::create_directories(o.out);
  std::ofstream(o.out + "/model_resolved.urdf") << writeModel(run.model);
}

void writeSummary(const nlohmann::json& j, const CommonOptions& o) {
  std::ofstream(o.out + "/summary.json") << j.dump(2) << "\n";
}

}  // namespace shearer
