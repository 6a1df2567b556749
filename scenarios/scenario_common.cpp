#include "scenario_common.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "model/gear_geometry.h"
#include "model/model_io.h"
#include "sim/guards.h"
#ifdef SHEARER_HAVE_VIZ
#include "viz/video_flags.h"
#endif

namespace shearer {
namespace {
constexpr double kRadPerSToRpm = 60.0 / (2.0 * M_PI);
/// The output period may undercut the step by round-off of 1 / rate.
constexpr double kPeriodRel = 1e-9;

// Edit distance of two names, case-insensitive (insertions, deletions, substitutions).
std::size_t editDistance(const std::string& a, const std::string& b) {
  auto lower = [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  };
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1,
                         prev[j - 1] + (lower(a[i - 1]) != lower(b[j - 1]) ? 1 : 0)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// A number for messages, 6 significant digits.
std::string shortNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A multi-line message (SimTK exceptions) as one line: lines trimmed, joined by spaces.
std::string oneLine(const std::string& text) {
  std::string out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(" \t");
    if (b == std::string::npos) continue;
    out += (out.empty() ? "" : " ") + line.substr(b, line.find_last_not_of(" \t\r") - b + 1);
  }
  return out;
}

std::string stripDashes(const std::string& s) {
  const auto b = s.find_first_not_of('-');
  return b == std::string::npos ? std::string() : s.substr(b);
}
}  // namespace

CLI::Validator finiteNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        std::size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::out_of_range&) {
          return "'" + text + "' is out of the range of a double";
        } catch (const std::invalid_argument&) {
          return "'" + text + "' is not a number";
        }
        if (used != text.size()) return "'" + text + "' is not a number";
        if (!std::isfinite(v)) return "'" + text + "' is not a finite number";
        return {};
      },
      "NUMBER", "finite number");
}

CLI::Validator wholeNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
          return "'" + text + "' is not a whole number >= 0";
        return {};
      },
      "UINT", "whole number");
}

void addCommonFlags(CLI::App& app, CommonOptions& o, const std::string& name,
                    double default_duration) {
  o.scenario = name;
  o.model_path = std::string(SHEARER_SOURCE_DIR) + "/models/shearer.urdf";
  o.out = "results/" + name;
  o.duration = default_duration;
  app.add_option("--model", o.model_path, "model file (URDF with shearer: extensions)")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--out", o.out, "output folder")->capture_default_str();
  app.add_option("--duration", o.duration, "simulated time, s")
      ->check(finiteNumber())
      ->check(CLI::Range(1e-4, 600.0))
      ->capture_default_str();
  app.add_option("--seed", o.seed, "seed of every random process")
      ->check(wholeNumber())
      ->capture_default_str();
  app.add_option("--output-rate", o.output_rate, "output rows per simulated second, Hz")
      ->check(finiteNumber())
      ->check(CLI::Range(1.0, 200000.0))
      ->capture_default_str();
  app.add_option("--step", o.step, "fixed integrator step, s")
      ->check(finiteNumber())
      ->check(CLI::Range(1e-7, 1e-4))
      ->capture_default_str();
  app.add_option("--overspeed", o.overspeed_rpm,
                 "motor speed that stops the run, r/min (default: 1.3 x the larger of the "
                 "operating speed and the speed reference)")
      ->check(finiteNumber())
      ->check(CLI::Range(1.0, 1e5));
  app.add_option("--drum-speed", o.drum_speed_rpm,
                 "operating drum speed, r/min (default: the model's operating point)")
      ->check(finiteNumber())
      ->check(CLI::Range(1.0, 200.0));
  app.add_option("--haul-speed", o.haul_speed_m_min,
                 "operating haul speed, m/min (default: the model's operating point)")
      ->check(finiteNumber())
      ->check(CLI::Range(0.01, 30.0));
  app.add_option("--integrator", o.integrator,
                 "rk3, rk4 (classic), rkm (Runge-Kutta-Merson) or rk2 (src/sim/simulation.h)")
      ->check(CLI::IsMember({"rk3", "rk4", "rkm", "rk2"}))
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
  app.add_option("--rhs", o.rhs,
                 "operator: derivatives from Simbody's operators after realize(Velocity); "
                 "realize: from realize(Acceleration) (the same numbers, slower)")
      ->check(CLI::IsMember({"operator", "realize"}))
      ->capture_default_str();
  app.add_flag("!--no-progress", o.progress, "no progress lines");
  app.add_flag("!--no-figures", o.figures, "do not draw the PNG figures");
#ifdef SHEARER_HAVE_VIZ
  viz::addVideoFlags(app, o.video);
#endif
  // Checks of the combination, once every flag has its value.
  app.parse_complete_callback([&o] {
    if (o.step * o.output_rate > 1.0 + kPeriodRel)
      throw CLI::ValidationError(
          "--output-rate", shortNumber(o.output_rate) + " Hz gives rows closer than the step " +
                               shortNumber(o.step) + " s, expected at most 1 / --step = " +
                               shortNumber(1.0 / o.step) + " Hz");
    if (o.out.empty()) throw CLI::ValidationError("--out", "empty, expected a folder name");
    std::error_code ec;
    if (std::filesystem::exists(o.out, ec) && !std::filesystem::is_directory(o.out, ec))
      throw CLI::ValidationError("--out", "'" + o.out + "' is a file, expected a folder");
  });
}

std::string suggestFlag(const CLI::App& app, const std::string& arg) {
  const std::string name = stripDashes(arg.substr(0, arg.find('=')));
  if (name.empty()) return {};
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const CLI::Option* opt : app.get_options()) {
    for (const std::string& l : opt->get_lnames()) {
      const std::size_t d = editDistance(name, l);
      if (d < best_d) {
        best_d = d;
        best = "--" + l;
      }
    }
    for (const std::string& sn : opt->get_snames()) {
      const std::size_t d = editDistance(name, sn);
      if (d < best_d) {
        best_d = d;
        best = "-" + sn;
      }
    }
  }
  // Close: at most a third of the name changes (two edits for short names).
  const std::size_t close = std::max<std::size_t>(2, name.size() / 3);
  return best_d <= close ? best : std::string();
}

std::string unknownFlagMessage(const CLI::App& app, const std::vector<std::string>& extras) {
  for (const std::string& a : extras) {
    if (a.size() < 2 || a[0] != '-') continue;
    const std::string flag = a.substr(0, a.find('='));
    const std::string nearest = suggestFlag(app, flag);
    return "unknown flag " + flag +
           (nearest.empty() ? std::string(" (see --help for the flags)")
                            : "; did you mean " + nearest + "?");
  }
  if (!extras.empty())
    return "unexpected argument '" + extras.front() + "' (a value without its flag?)";
  return "unexpected arguments";
}

int parseOrExplain(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ExtrasError&) {
    std::cerr << app.get_name() << ": " << unknownFlagMessage(app, app.remaining()) << "\n";
    return kExitBadInput;
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" of CLI11 with exit code 0.
    const int cli = app.exit(e);
    return cli == 0 ? kExitCompleted : kExitBadInput;
  }
  return -1;
}

int guardedMain(const std::string& name, const std::function<int()>& body) {
  try {
    return body();
  } catch (const CLI::Error& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const ModelError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << name << ": " << oneLine(e.what()) << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << name << ": internal error: " << oneLine(e.what()) << "\n";
    return kExitInternal;
  }
}

ScenarioRun prepareRun(const CommonOptions& o, const std::function<void(DriveTrain&)>& attach) {
  ScenarioRun run;
  std::vector<std::string> warnings;
  run.model = loadModel(o.model_path, &warnings);
  for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  // Operating-point overrides: the resolved model written next to the results carries them.
  if (o.drum_speed_rpm > 0)
    run.model.op.w_m = o.drum_speed_rpm / kRadPerSToRpm * totalRatio(run.model);
  if (o.haul_speed_m_min > 0) run.model.op.v_q = o.haul_speed_m_min / 60.0;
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
                         const std::vector<StatsWindow>& windows, bool keep_traces,
                         const std::vector<double>& ramp_ends) {
  std::filesystem::create_directories(o.out);
  RecordedRun rec;
  // Until the scenario writes its summary, the folder says the run is going on: a run
  // killed outright leaves this, and a reader can tell it from a finished one.
  {
    nlohmann::json running = summaryBase(o.scenario, o, run, rec);
    running["run"]["ended_by"] = "running";
    for (const char* k : {"statistics", "drive"}) running.erase(k);
    writeSummary(running, o);
  }
  rec.windows = windows;
  rec.csv_path = o.out + "/timeseries.csv";
  CsvRecorder csv(rec.csv_path, standardColumns(*run.train));
  std::vector<RunningStats> acc(csv.columns().size());
  std::vector<std::vector<RunningStats>> wacc(windows.size(),
                                              std::vector<RunningStats>(csv.columns().size()));
  const int c_alpha = csv.find("alpha_d_rad_s2"), c_irms = csv.find("i_rms_A");
  const int c_nref = csv.find("n_ref_rpm"), c_nm = csv.find("n_m_rpm");
  SimTK::MultibodySystem& sys = run.train->system();
  const DtcInductionMotor* dtc = run.train->dtcMotor();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  DriveFollowParams follow_params;
  follow_params.t_from = stats_from;
  DriveFollowMonitor follow(ramp_ends, dtc ? dtc->getDtcParams().d_T : nan,
                            dtc ? dtc->getDtcParams().T_max : nan, follow_params);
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
    if (dtc) {
      const DtcState& st = dtc->getDtcState(s);
      follow.add(t, row[c_nref], row[c_nm], st.T_ref, st.T_est);
    } else {
      follow.add(t, row[c_nref], row[c_nm], nan, nan);
    }
    if (!keep_traces) return;
    rec.t.push_back(t);
    rec.alpha_d.push_back(row[c_alpha]);
    rec.alpha_s.push_back(run.train->sun().getOneUDot(s, 0));
    rec.i_rms.push_back(c_irms >= 0 ? row[c_irms] : std::nan(""));
    rec.n_ref.push_back(row[c_nref]);
    rec.n_m.push_back(row[c_nm]);
  };
#ifdef SHEARER_HAVE_VIZ
  // Video and snapshot: frames are taken from the output callback's state when due.
  std::unique_ptr<viz::VideoRecorder> video;
  if (o.video.enabled()) {
    viz::VideoOptions vo = o.video;
    viz::clampToRun(vo, o.duration);
    if (vo.title.empty()) vo.title = run.model.name;
    video = std::make_unique<viz::VideoRecorder>(*run.train, vo);
    hooks.output = [&, record = hooks.output](const SimTK::State& s) {
      record(s);
      if (video->due(s.getTime()))
        video->frame(s,
                     viz::makeOverlay(*run.train, s, run.phase_at ? run.phase_at(s.getTime()) : "",
                                      run.allowable_A));
    };
  }
#endif
  // Runtime guards (src/sim/guards.h): the first diagnosis stops the run and is kept.
  GuardLimits limits = defaultGuardLimits();
  if (o.overspeed_rpm > 0) limits.overspeed = o.overspeed_rpm / kRadPerSToRpm;
  RunGuards guards(*run.train, limits);
  hooks.guard = [&guards, &sys](const SimTK::State& s) {
    sys.realize(s, SimTK::Stage::Velocity);
    return guards.check(s);
  };
  installStopSignalHandlers();
  const auto wall_start = std::chrono::steady_clock::now();
  try {
    std::unique_ptr<OperatorRhs> rhs;
    if (o.rhs == "operator")
      rhs = std::make_unique<OperatorRhs>(sys, run.train->rhsParts(), run.state);
    rec.result = simulate(sys, run.train->monitor(), run.state, o.duration,
                          IntegratorSettings{o.integrator, o.step, rhs.get()}, hooks);
  } catch (const std::exception& e) {
    // The integrator gave up inside a step (a NaN in a realization, a failed step) before
    // a check could see it: the run ends there, at its last recorded row, like a guard.
    rec.result = RunResult{};
    rec.result.t_end = csv.rows() > 0 ? csv.lastRow().front() : 0.0;
    rec.result.ended_by = "guard: integrator failed: " + oneLine(e.what());
    rec.result.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  }
  csv.flush();
#ifdef SHEARER_HAVE_VIZ
  if (video) {
    // A failed video costs the video only: the CSV and the summary are still written.
    try {
      video->finish();
      const viz::VideoStats& vs = video->stats();
      const double renders = std::max<long>(1, vs.renders);
      rec.video = {{"file", o.video.file},
                   {"snapshot", o.video.snapshot},
                   {"frames", vs.frames},
                   {"renders", vs.renders},
                   {"size", std::to_string(o.video.width) + "x" + std::to_string(o.video.height)},
                   {"fps", o.video.fps},
                   {"slowdown", o.video.slowdown},
                   {"render_ms_per_frame", vs.render_ms / renders},
                   {"overlay_ms_per_frame", vs.overlay_ms / renders},
                   {"write_ms_per_frame", vs.write_ms / renders},
                   {"run_wait_ms", vs.wait_ms},
                   {"renderer", vs.renderer}};
      if (!o.video.file.empty())
        std::cout << "video: " << o.video.file << " (" << vs.frames << " frames, "
                  << shortNumber(vs.render_ms / renders) << " ms render per frame)\n";
      if (!o.video.snapshot.empty()) std::cout << "snapshot: " << o.video.snapshot << "\n";
    } catch (const std::exception& e) {
      std::cerr << "video failed: " << oneLine(e.what()) << "\n";
      rec.video = {{"file", o.video.file}, {"error", oneLine(e.what())}};
    }
  }
#endif
  if (!rec.result.completed)
    std::cerr << "run stopped at t = " << rec.result.t_end << " s: " << rec.result.ended_by << "\n";
  rec.drive = follow.finish(rec.result.t_end, rec.result.completed);
  if (!rec.drive.followed) {
    std::istringstream lines(rec.drive.warning);
    for (std::string line; std::getline(lines, line);)
      std::cerr << "warning: the drive did not follow: " << line << "\n";
  }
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
                   {"rhs", o.rhs},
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
  if (!rec.video.is_null()) j["video"] = rec.video;
  nlohmann::json checks = nlohmann::json::array();
  for (const SpeedCheck& c : rec.drive.checks)
    checks.push_back({{"t_s", c.t_s},
                      {"what", c.what},
                      {"n_ref_rpm", c.n_ref_rpm},
                      {"n_m_rpm", c.n_m_rpm},
                      {"lag_rel", c.lag_rel},
                      {"ok", c.ok}});
  j["drive"] = {{"followed_reference", rec.drive.followed},
                {"speed_checks", checks},
                {"torque_deficit_s", rec.drive.torque_deficit_s},
                {"torque_deficit_max_Nm", rec.drive.torque_deficit_max_Nm},
                {"torque_limit_s", rec.drive.torque_limit_s},
                {"warning", rec.drive.warning}};
  return j;
}

int exitCodeOf(const RecordedRun& rec) {
  return rec.result.completed ? kExitCompleted : kExitStopped;
}

void writeResolvedModel(const ScenarioRun& run, const CommonOptions& o) {
  std::filesystem::create_directories(o.out);
  std::ofstream(o.out + "/model_resolved.urdf") << writeModel(run.model);
}

void writeSummary(const nlohmann::json& j, const CommonOptions& o) {
  const std::string path = o.out + "/summary.json", tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace shearer
