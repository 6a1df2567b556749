#include "cli.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "model/model_io.h"
#include "runtime/data_path.h"
#include "sim/format.h"
#ifdef SHEARER_HAVE_VIZ
#include "viz/video_flags.h"
#endif

namespace shearer {
namespace {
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

std::string stripDashes(const std::string& s) {
  const auto b = s.find_first_not_of('-');
  return b == std::string::npos ? std::string() : s.substr(b);
}
}  // namespace

bool isDecimalNumber(const std::string& text) {
  std::size_t i = 0;
  const std::size_t n = text.size();
  auto digits = [&] {
    const std::size_t from = i;
    while (i < n && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
    return i - from;
  };
  if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
  std::size_t mantissa = digits();
  if (i < n && text[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < n && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == n;
}

namespace {
/// Why `text` is not a finite decimal number, "" when it is one.
std::string notFiniteDecimal(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  const bool whole = !text.empty() && end == text.c_str() + text.size();
  if (!isDecimalNumber(text))
    return whole && !std::isfinite(v) ? "'" + text + "' is not a finite number"
                                      : "'" + text + "' is not a number (decimal digits)";
  if (!std::isfinite(v)) return "'" + text + "' is out of the range of a double";
  return {};
}
}  // namespace

CLI::Validator finiteNumber() {
  return CLI::Validator([](std::string& text) { return notFiniteDecimal(text); }, "NUMBER",
                        "finite number");
}

namespace {
/// Drops the leading zeros of a string of digits ("007" -> "7", "000" -> "0").
void dropLeadingZeros(std::string& digits, std::size_t from) {
  const std::size_t nz = digits.find_first_not_of('0', from);
  digits.erase(from, (nz == std::string::npos ? digits.size() - 1 : nz) - from);
}
}  // namespace

CLI::Validator wholeNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
          return "'" + text + "' is not a whole number >= 0";
        dropLeadingZeros(text, 0);
        return {};
      },
      "UINT", "whole number");
}

void requireDecimalNumbers(CLI::App& app) {
  // Floating point: the decimal form. Integers: digits with an optional sign, so that
  // CLI11's base-0 conversion reads them in decimal.
  const CLI::Validator decimal(
      [](std::string& text) -> std::string { return notFiniteDecimal(text); }, "");
  const CLI::Validator integer(
      [](std::string& text) -> std::string {
        const std::size_t from = !text.empty() && (text[0] == '-' || text[0] == '+') ? 1 : 0;
        if (text.size() == from || text.find_first_not_of("0123456789", from) != std::string::npos)
          return "'" + text + "' is not a whole number (decimal digits)";
        dropLeadingZeros(text, from);
        return {};
      },
      "");
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_type_size() == 0) continue;  // a flag without a value
    const std::string type = opt->get_type_name();
    if (type.rfind("FLOAT", 0) == 0)
      opt->check(decimal);
    else if (type.rfind("INT", 0) == 0 || type.rfind("UINT", 0) == 0)
      opt->check(integer);
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    requireDecimalNumbers(*sub);
}

namespace {
std::vector<std::string>& failureNotes() {
  static std::vector<std::string> notes;
  return notes;
}
}  // namespace

void noteOutputFailure(const std::string& what) {
  failureNotes().push_back(what);
}

const std::vector<std::string>& outputFailures() {
  return failureNotes();
}

unsigned commonFlagsOf(const std::string& name) {
  if (name == "steady_cut") return kRunFlags;
  if (name == "modal") return kModalFlags;
  return kRunFlagsWithFigures;
}

void addCommonFlags(CLI::App& app, CommonOptions& o, const std::string& name,
                    double default_duration) {
  addCommonFlags(app, o, name, default_duration, commonFlagsOf(name));
}

void addCommonFlags(CLI::App& app, CommonOptions& o, const std::string& name,
                    double default_duration, unsigned flags) {
  o.scenario = name;
  o.model_path = dataFile("models/shearer.urdf");
  o.out = "results/" + name;
  o.duration = default_duration;
  o.figures = (flags & kFlagFigures) != 0;
  auto has = [flags](CommonFlag f) { return (flags & f) != 0; };
  if (has(kFlagModel))
    app.add_option("--model", o.model_path, "model file (URDF with shearer: extensions)")
        ->check(CLI::ExistingFile)
        ->capture_default_str();
  if (has(kFlagOut)) app.add_option("--out", o.out, "output folder")->capture_default_str();
  if (has(kFlagDuration))
    app.add_option("--duration", o.duration, "simulated time, s")
        ->check(finiteNumber())
        ->check(CLI::Range(1e-4, 600.0))
        ->capture_default_str();
  if (has(kFlagSeed))
    app.add_option("--seed", o.seed,
                   "seed of every random process (the load fluctuation of a model with "
                   "fluctuation > 0; without one the results do not depend on it)")
        ->check(wholeNumber())
        ->capture_default_str();
  if (has(kFlagOutputRate))
    app.add_option("--output-rate", o.output_rate, "output rows per simulated second, Hz")
        ->check(finiteNumber())
        ->check(CLI::Range(1.0, 200000.0))
        ->capture_default_str();
  if (has(kFlagStep))
    app.add_option("--step", o.step, "fixed integrator step, s")
        ->check(finiteNumber())
        ->check(CLI::Range(1e-7, 1e-4))
        ->capture_default_str();
  if (has(kFlagOverspeed))
    app.add_option("--overspeed", o.overspeed_rpm,
                   "motor speed that stops the run, r/min (default: 1.3 x the larger of the "
                   "operating speed and the speed reference)")
        ->check(finiteNumber())
        ->check(CLI::Range(1.0, 1e5));
  if (has(kFlagDrumSpeed))
    app.add_option("--drum-speed", o.drum_speed_rpm,
                   "operating drum speed, r/min (default: the model's operating point)")
        ->check(finiteNumber())
        ->check(CLI::Range(1.0, 200.0));
  if (has(kFlagHaulSpeed))
    app.add_option("--haul-speed", o.haul_speed_m_min,
                   "operating haul speed, m/min (default: the model's operating point)")
        ->check(finiteNumber())
        ->check(CLI::Range(0.01, 30.0));
  if (has(kFlagIntegrator))
    app.add_option("--integrator", o.integrator,
                   "rk3, rk4 (classic), rkm (Runge-Kutta-Merson) or rk2 (src/sim/simulation.h)")
        ->check(CLI::IsMember({"rk3", "rk4", "rkm", "rk2"}))
        ->capture_default_str();
  if (has(kFlagStart))
    app.add_option("--start", o.start, "steady: consistent steady cutting; rest: from standstill")
        ->check(CLI::IsMember({"steady", "rest"}))
        ->capture_default_str();
  if (has(kFlagMeshForm))
    app.add_option("--mesh-form", o.mesh_form,
                   flags == kModalFlags
                       ? "mesh force as generalized or spatial forces (the finite-difference "
                         "stiffness, --stiffness fd, is taken from them; the analytic one "
                         "does not depend on it)"
                       : "mesh force as generalized or spatial forces")
        ->check(CLI::IsMember({"generalized", "spatial"}))
        ->capture_default_str();
  if (has(kFlagDrive))
    app.add_option("--drive", o.drive,
                   "model: the drive the file declares; ideal: ideal speed source")
        ->check(CLI::IsMember({"model", "ideal"}))
        ->capture_default_str();
  if (has(kFlagRhs))
    app.add_option("--rhs", o.rhs,
                   "operator: derivatives from the force elements and a constant M^-1, no "
                   "kinematics (Simbody's operators after realize(Velocity) for --mesh-form "
                   "spatial); realize: from realize(Acceleration) (the same numbers, slower)")
        ->check(CLI::IsMember({"operator", "realize"}))
        ->capture_default_str();
  if (has(kFlagProgress))
    app.add_flag("!--no-progress", o.progress, "no progress lines (the results do not change)");
  if (has(kFlagFigures)) app.add_flag("!--no-figures", o.figures, "do not draw the PNG figures");
#ifdef SHEARER_HAVE_VIZ
  if (has(kFlagVideo)) viz::addVideoFlags(app, o.video);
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
#ifdef SHEARER_HAVE_VIZ
    // A video or snapshot whose folder does not exist could not be written: refuse it
    // before anything is simulated.
    for (const auto& [flag, path] :
         {std::pair<const char*, const std::string*>{"--video", &o.video.file},
          {"--snapshot", &o.video.snapshot}}) {
      if (path->empty()) continue;
      const std::filesystem::path dir = std::filesystem::path(*path).parent_path();
      if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
        throw CLI::ValidationError(
            flag, "'" + *path + "': the folder '" + dir.string() + "' does not exist");
    }
#endif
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
  requireDecimalNumbers(app);
  bool check_only = false;
  app.add_flag(kCheckFlagsFlag, check_only, "check the flags and run nothing")->group("");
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
  return check_only ? kExitCompleted : -1;
}

int guardedMain(const std::string& name, const std::function<int()>& body) {
  try {
    const int rc = body();
    // An output asked for and not made: the run is not what the command line asked for.
    for (const std::string& what : outputFailures())
      std::cerr << name << ": internal error: " << oneLine(what) << "\n";
    return rc == kExitCompleted && !outputFailures().empty() ? kExitInternal : rc;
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

int exitCodeOf(const RecordedRun& rec) {
  return rec.result.completed ? kExitCompleted : kExitStopped;
}

void removeFlags(CLI::App& app, const std::vector<std::string>& flags) {
  for (const std::string& f : flags)
    if (CLI::Option* opt = app.get_option_no_throw(f)) app.remove_option(opt);
}

void addDiagnosticsFlags(CLI::App& app, RunDiagnosticsOptions& d) {
  app.add_option("--orders", d.order_shaft,
                 "order tracking of --order-signal at the angle of this shaft (drum or motor): "
                 "order_spectrum.csv, order_map.csv")
      ->check(CLI::IsMember({"drum", "motor"}));
  app.add_option("--order-signal", d.order_signal,
                 "column resampled at the shaft angle (a column of timeseries.csv)")
      ->capture_default_str();
  app.add_option("--order-samples", d.samples_per_rev,
                 "samples per shaft revolution of the order tracking")
      ->check(CLI::Range(4, 1 << 16))
      ->capture_default_str();
  app.add_option("--order-frame", d.frame_revs, "revolutions per frame of the order map")
      ->check(finiteNumber())
      ->check(CLI::Range(0.01, 1e6))
      ->capture_default_str();
  app.add_flag("--current-signature", d.current,
               "stator-current spectrum around the supply line and its sidebands at the "
               "planetary stage's frequencies: current_spectrum.csv");
}

}  // namespace shearer
