#include "cli.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "model/model_io.h"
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

int exitCodeOf(const RecordedRun& rec) {
  return rec.result.completed ? kExitCompleted : kExitStopped;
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
