// shearer_bench: what a simulated second of the drive train costs, and what it buys.
//
// For one scenario (steady cutting at the model's operating point, or scheme 1) it measures
// the full Simbody model (DTC every 20 us, switching meshes, 20 kHz output through the
// scenario recorder) at the scenarios' integrator settings, the same model on Simbody's own
// TimeStepper, the Simbody model with the ideal speed drive and no output, and the
// independent reference integrator of the same ideal-drive equations (src/reference), all in
// one run. Then the cost against simulated time and planet count, the change of the key
// outputs when the step is halved, the throughput of parallel runs, and the peak memory of a
// 6 s scheme. Every run except the sweep runs in a child process of its own, so its peak
// resident memory is its own. See bench/README.md.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "forces/constants.h"
#include "model/gear_geometry.h"
#include "model/model_io.h"
#include "reference/reference_model.h"
#include "runtime/data_path.h"
#include "scenario/scenario.h"
#include "sim/run.h"
#include "sim/simulation.h"
#include "system/drive_train.h"

namespace {

using namespace shearer;
using nlohmann::json;

/// Relative change of the key outputs that counts as converged (the bound).
constexpr double kConvergedRel = 0.005;
/// Speed rise of scheme 1, relative (the paper's 10 %).
constexpr double kSchemeRise = 0.10;
/// Output rate of the row that shows what the rows cost, Hz (the comparison row).
constexpr double kSparseOutputRate = 1000;
/// Sun teeth, planet teeth and ring teeth used for five planets: (z_s + z_r) / 5 = 16 is
/// whole, z_r = z_s + 2 z_p, and the planet tips (184 mm) clear each other (188 mm apart at
/// the default module and 160 mm carrier radius). The default 17/25/67 has 84 / 5 = 16.8.
constexpr int kFivePlanetTeeth[3] = {19, 21, 61};

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double wallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Peak resident memory of this process so far, MB.
double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in kB on Linux
}

/// What one run gives. Plain data: it crosses a pipe from the child that ran it.
struct Measure {
  double sim_s = 0;         ///< simulated time reached, s
  double wall_s = 0;        ///< wall-clock time of the run (setup excluded), s
  double cpu_s = 0;         ///< CPU time of the thread that ran it (setup excluded), s
  double setup_cpu_s = 0;   ///< CPU time of building the system and its steady state, s
  double evaluations = 0;   ///< force evaluations
  double steps = 0;         ///< integrator steps
  double output_bytes = 0;  ///< bytes of timeseries.csv
  double peak_rss_mb = 0;   ///< peak resident memory of the process that ran it, MB
  double T_cd_mean = 0;     ///< drum load: drum shaft torque mean over the statistics window, N m
  double i_rms_peak = 0;    ///< peak filtered RMS current over the window, A (NaN: ideal drive)
  double F_rms = 0;         ///< sun-planet 1 mesh force RMS about its mean over the window, N
  double alpha_rms = 0;     ///< drum acceleration RMS about its mean over the window, rad/s^2
  int completed = 0;
};

/// What a run is.
struct Case {
  enum class Kind {
    Scenario,  ///< the scenario run with its CSV, as the scenario executables do it
    Dynamics,  ///< simulate() alone, no output rows: the ideal-drive like-for-like
    Reference  ///< the reference RK4 integrator (ideal drive, no output)
  };
  std::string label;
  Kind kind = Kind::Scenario;
  Model model;
  bool dtc = true;           ///< the model's drive (DTC); false: the ideal speed drive
  bool scheme = false;       ///< scheme 1; false: steady cutting
  bool switching = true;     ///< false: every mesh at its mean stiffness (a diagnosis)
  bool switch_stops = true;  ///< steps end at the mesh-stiffness switches (MeshSwitchStops)
  double duration = 1;       ///< s
  IntegratorSettings integ;
  /// How the Simbody runs evaluate the derivatives: "operator" (system/operator_rhs.h) or
  /// "realize" (realize(Acceleration)).
  std::string rhs = "operator";
  double output_rate = 25000;  ///< Hz
  std::string out;             ///< folder of the CSV
};

/// Scheme 1 scaled to `duration` (the paper's 6 s: change at 1 s over 1 s).
Scenario scaledScheme1(const Model& m, double duration) {
  return makeScheme1(m, kSchemeRise, duration / 6, duration / 6, duration);
}

/// The statistics window of the key outputs: steady cutting after a settling fifth (at most
/// 0.2 s); scheme 1 after the change, as runScheme does (the last sixth).
StatsWindow keyWindow(const Case& c) {
  if (!c.scheme) return {"key", std::min(0.2, c.duration / 5), c.duration};
  const Scenario sc = scaledScheme1(c.model, c.duration);
  const double t0 = std::max(sc.t_change_end + c.duration / 12, c.duration - c.duration / 6);
  return {"key", t0, c.duration};
}

Measure runScenario(const Case& c) {
  Measure m;
  const double cpu0 = threadCpuSeconds();
  ScenarioRun run;
  run.model = c.model;
  BuildOptions b;
  b.use_model_drive = c.dtc;
  b.switching = c.switching;
  b.switch_stops = c.switch_stops;
  run.train = std::make_unique<DriveTrain>(run.model, b);
  Scenario sc;
  if (c.scheme) {
    sc = scaledScheme1(run.model, c.duration);
    attachScenario(*run.train, sc);
  }
  run.state = run.train->makeState();
  run.train->setSteadyRolling(run.state, run.model.op.w_m);
  RunOptions o;
  o.out = c.out;
  o.duration = c.duration;
  o.output_rate = c.output_rate;
  o.step = c.integ.step;
  o.integrator = c.integ.method;
  o.rhs = c.rhs;
  o.progress = false;
  const StatsWindow w = keyWindow(c);
  // The i_rms peak from the scheme's start (steady: over the key window).
  const StatsWindow peak{"peak", c.scheme ? sc.t_change : w.t0, c.duration};
  const double cpu1 = threadCpuSeconds(), wall1 = wallSeconds();
  // No traces in memory: the benchmark measures the streaming run, flat in memory.
  const RecordedRun rec = runAndRecord(run, o, w.t0, {w, peak});
  m.cpu_s = threadCpuSeconds() - cpu1;
  m.wall_s = wallSeconds() - wall1;
  m.setup_cpu_s = cpu1 - cpu0;
  m.sim_s = rec.result.t_end;
  m.completed = rec.result.completed;
  m.evaluations = static_cast<double>(rec.result.realizations);
  m.steps = static_cast<double>(rec.result.steps);
  m.output_bytes = static_cast<double>(std::filesystem::file_size(rec.csv_path));
  m.T_cd_mean = rec.at("key", "T_cd_Nm").mean;
  m.F_rms = rec.at("key", "F_sp1_N").rms_fluct;
  m.alpha_rms = rec.at("key", "alpha_d_rad_s2").rms_fluct;
  m.i_rms_peak = c.dtc ? rec.at("peak", "i_rms_A").max : std::nan("");
  return m;
}

Measure runDynamics(const Case& c) {
  Measure m;
  const double cpu0 = threadCpuSeconds();
  BuildOptions b;
  b.use_model_drive = c.dtc;
  // Like for like with the reference integrator, which steps over the switches.
  b.switch_stops = false;
  DriveTrain train(c.model, b);
  SimTK::State s = train.makeState();
  train.setSteadyRolling(s, c.model.op.w_m);
  std::unique_ptr<OperatorRhs> rhs;
  IntegratorSettings integ = c.integ;
  if (c.rhs == "operator") {
    rhs = std::make_unique<OperatorRhs>(train.getSystem(), train.calcRhsParts(), s);
    integ.rhs = rhs.get();
  }
  const double cpu1 = threadCpuSeconds(), wall1 = wallSeconds();
  RunHooks hooks;
  hooks.progress = false;
  const RunResult r = simulate(train.updSystem(), train.updMonitor(), s, c.duration, integ, hooks);
  m.cpu_s = threadCpuSeconds() - cpu1;
  m.wall_s = wallSeconds() - wall1;
  m.setup_cpu_s = cpu1 - cpu0;
  m.sim_s = r.t_end;
  m.completed = r.completed;
  m.evaluations = static_cast<double>(r.realizations);
  m.steps = static_cast<double>(r.steps);
  m.i_rms_peak = m.T_cd_mean = m.F_rms = m.alpha_rms = std::nan("");
  return m;
}

Measure runReference(const Case& c) {
  Measure m;
  const double cpu0 = threadCpuSeconds();
  const Model& md = c.model;
  reference::Options ro;
  ro.h = c.integ.step;
  ro.load = reference::Options::Load::Goktan;
  ro.w_ref = md.op.w_m;
  ro.v_q = md.op.v_q;
  ro.sigma_t = md.op.hard ? md.coal.sigma_t_hard : md.coal.sigma_t_soft;
  reference::ReferenceModel ref(md, ro);
  const double w_d = md.op.w_m / totalRatio(md);
  ref.setLoadedRolling(md.op.w_m, steadyDrumTorque(md, w_d, md.op.v_q, ro.sigma_t));
  const double cpu1 = threadCpuSeconds(), wall1 = wallSeconds();
  ref.advanceTo(c.duration);
  m.cpu_s = threadCpuSeconds() - cpu1;
  m.wall_s = wallSeconds() - wall1;
  m.setup_cpu_s = cpu1 - cpu0;
  m.sim_s = ref.time();
  m.completed = 1;
  m.steps = std::round(ref.time() / ro.h);
  m.evaluations = 4 * m.steps;  // classical RK4
  m.i_rms_peak = m.T_cd_mean = m.F_rms = m.alpha_rms = std::nan("");
  return m;
}

Measure runCase(const Case& c) {
  Measure m;
  switch (c.kind) {
    case Case::Kind::Scenario:
      m = runScenario(c);
      break;
    case Case::Kind::Dynamics:
      m = runDynamics(c);
      break;
    case Case::Kind::Reference:
      m = runReference(c);
      break;
  }
  m.peak_rss_mb = peakRssMb();
  return m;
}

/// Runs `c` in a child process, so the peak resident memory measured is that run's alone.
Measure runIsolated(const Case& c) {
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("pipe failed");
  std::cout.flush();
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fd[0]);
    int rc = 0;
    try {
      const Measure m = runCase(c);
      if (write(fd[1], &m, sizeof m) != static_cast<ssize_t>(sizeof m)) rc = 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", c.label.c_str(), e.what());
      rc = 1;
    }
    close(fd[1]);
    _exit(rc);
  }
  close(fd[1]);
  Measure m;
  const ssize_t n = read(fd[0], &m, sizeof m);
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (n != static_cast<ssize_t>(sizeof m) || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("run '" + c.label + "' failed");
  return m;
}

/// The model with N planets, equally spaced. Five planets take kFivePlanetTeeth, with the
/// input shaft ratio changed so the total ratio (and the operating point) stays the same.
Model withPlanets(const Model& base, int N) {
  Model m = base;
  PlanetaryParams& p = m.planetary;
  if ((p.z_s + p.z_r) % N != 0) {
    const double ratio_before = 1.0 + static_cast<double>(p.z_r) / p.z_s;
    p.z_s = kFivePlanetTeeth[0];
    p.z_p = kFivePlanetTeeth[1];
    p.z_r = kFivePlanetTeeth[2];
    m.input_shaft.ratio *= ratio_before / (1.0 + static_cast<double>(p.z_r) / p.z_s);
  }
  p.N = N;
  p.planet_angles.clear();
  for (int n = 0; n < N; ++n) p.planet_angles.push_back(kTwoPi * n / N);
  validateModel(m);
  return m;
}

double perSim(double x, const Measure& m) {
  return m.sim_s > 0 ? x / m.sim_s : 0.0;
}

json toJson(const Measure& m) {
  auto num = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  return {{"sim_s", m.sim_s},
          {"wall_per_sim_s", perSim(m.wall_s, m)},
          {"cpu_per_sim_s", perSim(m.cpu_s, m)},
          {"setup_cpu_s", m.setup_cpu_s},
          {"evaluations_per_sim_s", perSim(m.evaluations, m)},
          {"steps_per_sim_s", perSim(m.steps, m)},
          {"us_per_evaluation", m.evaluations > 0 ? 1e6 * m.cpu_s / m.evaluations : 0.0},
          {"peak_rss_MB", m.peak_rss_mb},
          {"output_bytes_per_sim_s", perSim(m.output_bytes, m)},
          {"T_cd_mean_Nm", num(m.T_cd_mean)},
          {"i_rms_peak_A", num(m.i_rms_peak)},
          {"F_sp1_rms_N", num(m.F_rms)},
          {"alpha_d_rms_rad_s2", num(m.alpha_rms)},
          {"completed", m.completed != 0}};
}

void printHeader(const char* first) {
  std::printf("%-34s %8s %8s %10s %8s %8s %10s\n", first, "wall/s", "cpu/s", "evals/s", "us/eval",
              "RSS MB", "bytes/s");
}

void printRow(const std::string& label, const Measure& m) {
  std::printf("%-34s %8.3f %8.3f %10.0f %8.2f %8.1f %10.3g\n", label.c_str(), perSim(m.wall_s, m),
              perSim(m.cpu_s, m), perSim(m.evaluations, m),
              m.evaluations > 0 ? 1e6 * m.cpu_s / m.evaluations : 0.0, m.peak_rss_mb,
              perSim(m.output_bytes, m));
  std::fflush(stdout);
}

double relChange(double coarse, double fine) {
  return std::abs(coarse - fine) / std::max(std::abs(fine), 1e-300);
}

/// Key outputs at step h and h/2: the three relative changes and the cost of both.
json convergence(Case c, const std::string& tag, bool print) {
  Case fine = c;
  fine.integ.step = c.integ.step / 2;
  c.label = tag + " h";
  fine.label = tag + " h/2";
  const Measure a = runIsolated(c), b = runIsolated(fine);
  const double d_T = relChange(a.T_cd_mean, b.T_cd_mean);
  const double d_i = c.dtc ? relChange(a.i_rms_peak, b.i_rms_peak) : 0.0;
  const double d_F = relChange(a.F_rms, b.F_rms);
  // Not one of the three criteria: the drum acceleration carries the 5 kHz modes, where a
  // coarse step's numerical damping shows first.
  const double d_a = relChange(a.alpha_rms, b.alpha_rms);
  const bool ok = d_T < kConvergedRel && d_i < kConvergedRel && d_F < kConvergedRel;
  if (print)
    std::printf("%-12s %9.2g %9.3f %9.4f %9.4f %9.4f %9.4f %9.4f   %s\n", c.integ.method.c_str(),
                c.integ.step, perSim(a.cpu_s, a), 100 * d_T, 100 * d_i, 100 * d_F,
                100 * std::max({d_T, d_i, d_F}), 100 * d_a, ok ? "converged" : "NOT converged");
  return {{"method", c.integ.method}, {"step_s", c.integ.step},    {"at_h", toJson(a)},
          {"at_h_half", toJson(b)},   {"change_T_cd_mean", d_T},   {"change_i_rms_peak", d_i},
          {"change_F_sp1_rms", d_F},  {"change_alpha_d_rms", d_a}, {"converged", ok}};
}

/// `runs` copies of `c` (each its own DriveTrain and CSV folder) on `threads` threads.
json sweep(const Case& c, int runs, int threads) {
  std::atomic<int> next{0};
  std::atomic<int> failed{0};
  std::vector<double> cpu(runs, 0.0);
  const double wall0 = wallSeconds();
  auto worker = [&] {
    for (int k = next++; k < runs; k = next++) {
      Case ck = c;
      ck.out = c.out + "/run" + std::to_string(k);
      try {
        const double cpu0 = threadCpuSeconds();
        const Measure m = runCase(ck);
        cpu[k] = threadCpuSeconds() - cpu0;
        if (!m.completed) ++failed;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "sweep run %d: %s\n", k, e.what());
        ++failed;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  const double wall = wallSeconds() - wall0;
  double cpu_sum = 0;
  for (double x : cpu) cpu_sum += x;
  // Thread safety: every run is the same case, so every CSV must equal the first, byte for
  // byte, whatever ran beside it.
  auto slurp = [](const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  };
  const std::string first = slurp(c.out + "/run0/timeseries.csv");
  bool identical = !first.empty();
  for (int k = 1; k < runs && identical; ++k)
    identical = slurp(c.out + "/run" + std::to_string(k) + "/timeseries.csv") == first;
  return {{"threads", threads},
          {"outputs_identical", identical},
          {"runs", runs},
          {"failed", failed.load()},
          {"sim_s_per_run", c.duration},
          {"wall_s", wall},
          {"cpu_s", cpu_sum},
          {"runs_per_hour", wall > 0 ? 3600.0 * runs / wall : 0.0},
          {"sim_s_per_wall_s", wall > 0 ? runs * c.duration / wall : 0.0}};
}

/// The sweep in a child process, for its peak memory with every thread's run alive.
json sweepIsolated(const Case& c, int runs, int threads) {
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("pipe failed");
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    json j = sweep(c, runs, threads);
    j["peak_rss_MB"] = peakRssMb();
    const std::string text = j.dump();
    const bool ok = write(fd[1], text.data(), text.size()) == static_cast<ssize_t>(text.size());
    close(fd[1]);
    _exit(ok ? 0 : 1);
  }
  close(fd[1]);
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = read(fd[0], buf, sizeof buf)) > 0;) text.append(buf, n);
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error("sweep failed");
  return json::parse(text);
}

std::vector<double> parseList(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) v.push_back(std::stod(item));
  return v;
}

/// The fixed-step methods of the loop (src/sim/simulation.h): --integrator takes these, and
/// --study these and Simbody's (simbody-rk3, simbody-rkm, simbody-rk2, simbody-se).
const std::vector<std::string> kLoopMethods = {"rk3", "rk4", "rkm", "rk2", "se"};
const std::vector<std::string> kSimbodyMethods = {"simbody-rk3", "simbody-rkm", "simbody-rk2",
                                                  "simbody-se"};

/// Why list `text` (comma-separated numbers, each > 0, whole numbers when `whole`) is not
/// one, "" when it is.
std::string listProblem(const std::string& text, bool whole) {
  std::stringstream ss(text);
  int count = 0;
  for (std::string item; std::getline(ss, item, ',');) {
    if (item.empty()) continue;
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    const bool decimal = item.find_first_not_of("0123456789.eE+-") == std::string::npos;
    if (!decimal || end != item.c_str() + item.size() || !(v > 0) || !std::isfinite(v) ||
        (whole && v != std::floor(v)))
      return "'" + item + "' is not " + (whole ? "a whole number > 0" : "a number > 0");
    ++count;
  }
  return count > 0 ? "" : "no values in '" + text + "'";
}

/// Why --study `text` (METHOD:STEP,...) is not one, "" when it is.
std::string studyProblem(const std::string& text) {
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    const auto colon = item.find(':');
    if (colon == std::string::npos) return "'" + item + "': expected METHOD:STEP";
    const std::string m = item.substr(0, colon);
    if (std::find(kLoopMethods.begin(), kLoopMethods.end(), m) == kLoopMethods.end() &&
        std::find(kSimbodyMethods.begin(), kSimbodyMethods.end(), m) == kSimbodyMethods.end())
      return "'" + item + "': unknown method '" + m +
             "' (rk3, rk4, rkm, rk2, se, or simbody-rk3, -rkm, -rk2, -se)";
    const std::string step = listProblem(item.substr(colon + 1), false);
    if (!step.empty()) return "'" + item + "': the step " + step;
    if (std::stod(item.substr(colon + 1)) > 1e-4)
      return "'" + item + "': the step must be at most 1e-4 s";
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "shearer_bench: cost of the Simbody drive train against the reference integrator, "
      "scaling, accuracy, sweep throughput and memory (bench/README.md)"};
  std::string model_path = dataFile("models/shearer.urdf");
  std::string scenario = "steady";
  double duration = 1.0;
  IntegratorSettings integ;  // the scenarios' defaults
  std::string rhs = "operator";
  double output_rate = 25000;
  std::string out = (std::filesystem::temp_directory_path() / "shearer_bench").string();
  bool as_json = false;
  bool skip_stepper = false, skip_sweep = false, skip_memory = false, table_only = false;
  bool mean_stiffness = false, no_switch_stops = false;
  std::string times_text = "1,2,4";
  std::string planets_text = "3,4,5";
  std::string study_text;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int sweep_runs = 0;
  double sweep_duration = 0.5;
  double memory_duration = 6.0;
  app.add_option("--model", model_path, "model file")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--scenario", scenario, "steady (cutting at the operating point) or scheme1")
      ->check(CLI::IsMember({"steady", "scheme1"}))
      ->capture_default_str();
  app.add_option("--duration", duration, "simulated time of the main runs, s")
      ->check(CLI::Range(0.01, 600.0))
      ->capture_default_str();
  app.add_option("--integrator", integ.method,
                 "integrator of the Simbody runs: rk3, rk4, rkm, rk2 or se (simulation.h)")
      ->check(CLI::IsMember(kLoopMethods))
      ->capture_default_str();
  app.add_option("--step", integ.step, "integrator step of the Simbody runs, s")
      ->check(CLI::Range(1e-7, 1e-4))
      ->capture_default_str();
  app.add_option("--output-rate", output_rate, "output rows per simulated second, Hz")
      ->check(CLI::Range(1.0, 200000.0))
      ->capture_default_str();
  app.add_option("--rhs", rhs, "operator or realize: how the Simbody runs get dy/dt")
      ->check(CLI::IsMember({"operator", "realize"}))
      ->capture_default_str();
  app.add_option("--times", times_text, "simulated times of the scaling runs, s (list)")
      ->check(CLI::Validator([](std::string& v) { return listProblem(v, false); }, "LIST"))
      ->capture_default_str();
  app.add_option("--planets", planets_text, "planet counts of the scaling runs (list)")
      ->check(CLI::Validator([](std::string& v) { return listProblem(v, true); }, "LIST"))
      ->capture_default_str();
  app.add_option("--study", study_text,
                 "integrator study instead of the default benchmark: METHOD:STEP,... each run "
                 "at STEP and STEP/2 on --scenario for --duration")
      ->check(CLI::Validator([](std::string& v) { return studyProblem(v); }, "METHOD:STEP,..."))
      ->capture_default_str();
  app.add_option("--threads", threads, "threads of the parallel sweep")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--sweep-runs", sweep_runs, "runs per sweep (0: 2 x threads)")
      ->check(CLI::Range(0, 10000));
  app.add_option("--sweep-duration", sweep_duration, "simulated time of each sweep run, s")
      ->check(CLI::Range(0.01, 600.0))
      ->capture_default_str();
  app.add_option("--memory-duration", memory_duration,
                 "simulated time of the scheme-1 memory run, s")
      ->check(CLI::Range(0.01, 600.0))
      ->capture_default_str();
  app.add_option("--out", out, "scratch folder for the runs' CSV files")->capture_default_str();
  app.add_flag("--json", as_json, "print the results as JSON instead of tables");
  app.add_flag("--skip-stepper", skip_stepper, "leave out the Simbody TimeStepper run");
  app.add_flag("--skip-sweep", skip_sweep, "leave out the parallel sweep");
  app.add_flag("--skip-memory", skip_memory, "leave out the 6 s scheme memory run");
  app.add_flag("--table-only", table_only, "only the (a) against (b) table");
  app.add_flag("--no-switch-stops", no_switch_stops,
               "let the mesh-stiffness switches fall inside the integrator steps (the error "
               "that the stops of system/mesh_switch_stops.h remove)");
  app.add_flag("--mean-stiffness", mean_stiffness,
               "every mesh at its mean stiffness (no switching), to tell the switches' share of "
               "the step error");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help is CLI11's "error" 0; a bad flag is bad input, exit 2 (README.md, "Exit codes").
    return app.exit(e) == 0 ? 0 : 2;
  }
  const bool print = !as_json;
  if (sweep_runs == 0) sweep_runs = 2 * threads;

  try {
    const Model base = loadModel(model_path);
    std::filesystem::create_directories(out);
    json j;
    j["machine"] = {{"cores", std::thread::hardware_concurrency()}};
    j["model"] = {{"file", model_path}, {"name", base.name}, {"planets", base.planetary.N}};
    j["settings"] = {{"scenario", scenario},          {"duration_s", duration},
                     {"integrator", integ.method},    {"step_s", integ.step},
                     {"output_rate_Hz", output_rate}, {"rhs", rhs}};

    Case full;
    full.model = base;
    full.scheme = scenario == "scheme1";
    full.switching = !mean_stiffness;
    full.switch_stops = !no_switch_stops;
    full.duration = duration;
    full.integ = integ;
    full.rhs = rhs;
    full.output_rate = output_rate;
    full.out = out + "/full";

    if (!study_text.empty()) {
      if (print) {
        std::printf("integrator study: %s, %g s, key outputs at h against h/2 (%%)\n",
                    scenario.c_str(), duration);
        std::printf("%-12s %9s %9s %9s %9s %9s %9s %9s\n", "method", "h s", "cpu/s", "T_cd",
                    "i_rms pk", "F_sp1 rms", "worst", "alpha_d");
      }
      std::stringstream ss(study_text);
      for (std::string item; std::getline(ss, item, ',');) {
        const auto colon = item.find(':');
        if (colon == std::string::npos) throw std::invalid_argument("--study: METHOD:STEP");
        Case c = full;
        c.integ.method = item.substr(0, colon);
        c.integ.step = std::stod(item.substr(colon + 1));
        c.out = out + "/study";
        j["study"].push_back(convergence(c, item, print));
      }
      if (as_json) std::cout << j.dump(2) << "\n";
      return 0;
    }

    // ---- (a) against (b), one scenario, one run each ---------------------------------
    if (print) {
      std::printf(
          "shearer_bench on %s (%d planets), %u cores; %s, %g s simulated; %s at %g s; "
          "output %g Hz\n\n",
          base.name.c_str(), base.planetary.N, std::thread::hardware_concurrency(),
          scenario.c_str(), duration, integ.method.c_str(), integ.step, output_rate);
      printHeader("run (per simulated second)");
    }
    std::vector<std::pair<std::string, Case>> table;
    {
      Case c = full;
      c.label = "(a) full model, " + integ.method + ", " + rhs;
      table.push_back({"full", c});
      // The other right-hand side on the same run, for the table of configurations.
      Case other = full;
      other.rhs = rhs == "operator" ? "realize" : "operator";
      other.label = "(a) full model, " + integ.method + ", " + other.rhs;
      table.push_back({"full_other_rhs", other});
      // The cost of the rows: the same run with 1 kHz output (a row every 50 steps).
      Case sparse = full;
      sparse.output_rate = kSparseOutputRate;
      sparse.label = "(a) same, 1 kHz output";
      table.push_back({"full_sparse_output", sparse});
      if (!skip_stepper) {
        // Simbody has no classic RK4: the loop against Simbody's TimeStepper is measured on
        // RK3 at half the step (the step RK3 needs for the same accuracy).
        Case t = full;
        if (integ.method == "rk4") {
          t.integ = {"rk3", integ.step / 2};
          Case loop3 = t;
          loop3.label = "(a) full model, rk3 at h/2";
          table.push_back({"full_rk3_loop", loop3});
          t.label = "(a) rk3 at h/2, Simbody TimeStepper";
        } else {
          t.label = "(a) same, Simbody TimeStepper";
        }
        t.integ.method = "simbody-" + t.integ.method;
        table.push_back({"full_simbody_time_stepper", t});
      }
      Case ideal = full;
      ideal.kind = Case::Kind::Dynamics;
      ideal.dtc = false;
      ideal.scheme = false;
      ideal.label = "(a') ideal drive, no output";
      table.push_back({"ideal_dynamics", ideal});
      Case ref = ideal;
      ref.kind = Case::Kind::Reference;
      ref.label = "(b) reference RK4, same step";
      table.push_back({"reference", ref});
    }
    json jt;
    for (auto& [key, c] : table) {
      const Measure m = runIsolated(c);
      jt[key] = toJson(m);
      jt[key]["label"] = c.label;
      if (print) printRow(c.label, m);
    }
    auto ratio = [&](const char* a, const char* b, const char* what) {
      const double x = jt[a][what].get<double>(), y = jt[b][what].get<double>();
      return y > 0 ? x / y : 0.0;
    };
    j["table"] = jt;
    j["ratios"] = {
        {"full_over_reference_cpu_per_sim_s", ratio("full", "reference", "cpu_per_sim_s")},
        {"ideal_over_reference_cpu_per_sim_s",
         ratio("ideal_dynamics", "reference", "cpu_per_sim_s")},
        {"ideal_over_reference_us_per_evaluation",
         ratio("ideal_dynamics", "reference", "us_per_evaluation")},
        {"other_rhs_over_full_cpu_per_sim_s", ratio("full_other_rhs", "full", "cpu_per_sim_s")},
        {"real_time_factor_full_cpu", jt["full"]["cpu_per_sim_s"]},
        {"real_time_factor_full_wall", jt["full"]["wall_per_sim_s"]}};
    if (!skip_stepper)
      j["ratios"]["time_stepper_over_loop_cpu_per_sim_s"] =
          ratio("full_simbody_time_stepper",
                jt.contains("full_rk3_loop") ? "full_rk3_loop" : "full", "cpu_per_sim_s");
    if (print) {
      std::printf(
          "\nratio a/b (CPU per simulated second): full %.1f, ideal-drive a'/b %.1f; "
          "per evaluation a'/b %.1f\n",
          j["ratios"]["full_over_reference_cpu_per_sim_s"].get<double>(),
          j["ratios"]["ideal_over_reference_cpu_per_sim_s"].get<double>(),
          j["ratios"]["ideal_over_reference_us_per_evaluation"].get<double>());
      std::printf(
          "real-time factor of the full model: %.2f s CPU (%.2f s wall) per simulated "
          "second\n",
          j["ratios"]["real_time_factor_full_cpu"].get<double>(),
          j["ratios"]["real_time_factor_full_wall"].get<double>());
    }

    if (table_only) {
      if (as_json) std::cout << j.dump(2) << "\n";
      return 0;
    }

    // ---- cost against simulated time and planets -----------------------------------------
    if (print) {
      std::printf("\ncost against simulated time (full model)\n");
      printHeader("simulated time");
    }
    for (double T : parseList(times_text)) {
      Case c = full;
      c.duration = T;
      c.label = std::to_string(T).substr(0, 4) + " s";
      const Measure m = runIsolated(c);
      json r = toJson(m);
      r["duration_s"] = T;
      j["scaling_time"].push_back(r);
      if (print) printRow(c.label, m);
    }
    if (print) {
      std::printf("\ncost against planets (full model)\n");
      printHeader("planets");
    }
    for (double Nd : parseList(planets_text)) {
      const int N = static_cast<int>(Nd);
      Case c = full;
      c.model = withPlanets(base, N);
      c.label = std::to_string(N) + " planets (z " + std::to_string(c.model.planetary.z_s) + "/" +
                std::to_string(c.model.planetary.z_p) + "/" +
                std::to_string(c.model.planetary.z_r) + ")";
      const Measure m = runIsolated(c);
      json r = toJson(m);
      r["planets"] = N;
      r["teeth"] = {c.model.planetary.z_s, c.model.planetary.z_p, c.model.planetary.z_r};
      j["scaling_planets"].push_back(r);
      if (print) printRow(c.label, m);
    }

    // ---- accuracy beside the cost ----------------------------------------------------------
    if (print) {
      std::printf("\naccuracy beside the cost: key outputs at h against h/2, %%\n");
      std::printf("%-12s %9s %9s %9s %9s %9s %9s %9s\n", "method", "h s", "cpu/s", "T_cd",
                  "i_rms pk", "F_sp1 rms", "worst", "alpha_d");
    }
    j["accuracy"] = convergence(full, integ.method, print);

    // ---- parallel sweep ----------------------------------------------------------------------
    if (!skip_sweep) {
      Case c = full;
      c.duration = sweep_duration;
      c.scheme = false;
      c.out = out + "/sweep";
      const json one = sweepIsolated(c, sweep_runs, 1);
      const json all = sweepIsolated(c, sweep_runs, threads);
      j["sweep"] = {{"one_thread", one},
                    {"all_threads", all},
                    {"speedup", all["runs_per_hour"].get<double>() /
                                    std::max(1e-12, one["runs_per_hour"].get<double>())}};
      if (print)
        std::printf(
            "\nsweep of %d steady-cutting runs of %g s: 1 thread %.0f runs/h, %d threads "
            "%.0f runs/h (x%.2f), peak RSS %.0f MB, outputs identical: %s\n",
            sweep_runs, sweep_duration, one["runs_per_hour"].get<double>(), threads,
            all["runs_per_hour"].get<double>(), j["sweep"]["speedup"].get<double>(),
            all["peak_rss_MB"].get<double>(),
            one["outputs_identical"].get<bool>() && all["outputs_identical"].get<bool>() ? "yes"
                                                                                         : "NO");
    }

    // ---- memory of a long scheme -------------------------------------------------------------
    if (!skip_memory) {
      Case c = full;
      c.scheme = true;
      c.duration = memory_duration;
      c.label = "scheme 1, " + std::to_string(memory_duration).substr(0, 4) + " s";
      const Measure m = runIsolated(c);
      j["memory"] = toJson(m);
      if (print) {
        std::printf("\nmemory: %s at %g Hz output\n", c.label.c_str(), output_rate);
        printHeader("run");
        printRow(c.label, m);
      }
    }
    if (as_json) std::cout << j.dump(2) << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "shearer_bench: " << e.what() << "\n";
    return 2;
  }
}
