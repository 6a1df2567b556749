#include "app/modal_app.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "analysis/modal.h"
#include "app/run_options.h"
#include "app/scheme_run.h"
#include "forces/constants.h"
#include "model/gear_geometry.h"
#include "model/model_io.h"
#include "sim/output_folder.h"

namespace shearer {

namespace {

/// Two modes belong to one band when their single- and double-tooth frequencies agree to this
/// relative difference (repeated planet modes), -.
constexpr double kSameBandRel = 1e-6;
/// The default top order reaches this factor above the highest mode at the operating speed.
constexpr double kOrderMargin = 1.1;

/// Parses "A:B" into two numbers; throws CLI::ValidationError naming the flag.
std::pair<double, double> parseRange(const std::string& flag, const std::string& text) {
  const auto colon = text.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    const std::string sa = text.substr(0, colon), sb = text.substr(colon + 1);
    if (!isDecimalNumber(sa) || !isDecimalNumber(sb)) throw std::invalid_argument("not decimal");
    std::size_t used_a = 0, used_b = 0;
    const double a = std::stod(sa, &used_a);
    const double b = std::stod(sb, &used_b);
    if (used_a != sa.size() || used_b != sb.size() || !(a < b))
      throw std::invalid_argument("not a range");
    return {a, b};
  } catch (const std::exception&) {
    throw CLI::ValidationError(flag, "expected LOW:HIGH with LOW < HIGH, got '" + text + "'");
  }
}

std::size_t conditionIndex(const ModalResult& r, const std::string& name) {
  for (std::size_t c = 0; c < r.conditions.size(); ++c)
    if (r.conditions[c].name == name) return c;
  throw std::logic_error("no meshing condition " + name);
}

/// A Campbell band: modes with the same single- to double-tooth frequency range.
struct Band {
  std::vector<int> modes;
  std::string kind;
  double f_single = 0, f_double = 0, f_mean = 0;
  double f_min = 0, f_max = 0;    ///< over every condition, Hz
  int k_lo = 0, k_hi = -1;        ///< orders crossing the band inside the speed range
  int k_op_lo = 0, k_op_hi = -1;  ///< orders inside the band at the operating speed
};

std::vector<Band> campbellBands(const ModalResult& r, double fm_lo, double fm_hi, double fm_op,
                                int k1, int k2) {
  const std::size_t cs = conditionIndex(r, "single"), cd = conditionIndex(r, "double"),
                    cm = conditionIndex(r, "mean");
  std::vector<Band> bands;
  for (std::size_t j = 0; j < r.modes[cs].size(); ++j) {
    if (r.modes[cs][j].kind == "rigid") continue;
    const double fs = r.modes[cs][j].f_hz, fd = r.modes[cd][j].f_hz;
    if (!bands.empty() && std::abs(bands.back().f_single - fs) <= kSameBandRel * fs &&
        std::abs(bands.back().f_double - fd) <= kSameBandRel * fd) {
      bands.back().modes.push_back(static_cast<int>(j));
      continue;
    }
    Band b;
    b.modes = {static_cast<int>(j)};
    b.kind = r.modes[cs][j].kind;
    b.f_single = fs;
    b.f_double = fd;
    b.f_mean = r.modes[cm][j].f_hz;
    b.f_min = b.f_max = fs;
    for (const auto& modes : r.modes) {
      b.f_min = std::min(b.f_min, modes[j].f_hz);
      b.f_max = std::max(b.f_max, modes[j].f_hz);
    }
    b.k_lo = std::max(k1, static_cast<int>(std::ceil(b.f_min / fm_hi)));
    b.k_hi = std::min(k2, static_cast<int>(std::floor(b.f_max / fm_lo)));
    b.k_op_lo = std::max(k1, static_cast<int>(std::ceil(b.f_min / fm_op)));
    b.k_op_hi = std::min(k2, static_cast<int>(std::floor(b.f_max / fm_op)));
    bands.push_back(b);
  }
  return bands;
}

std::string orderRange(int a, int b) {
  if (b < a) return "none";
  return a == b ? std::to_string(a) : std::to_string(a) + "-" + std::to_string(b);
}

nlohmann::json conditionJson(const MeshCondition& c) {
  nlohmann::json j = {{"name", c.name}, {"cycle_fraction", c.cycle_fraction}};
  if (c.sp_double.empty()) {
    j["contact"] = "mean";
  } else {
    j["sun_planet_double"] = c.sp_double;
    j["ring_planet_double"] = c.rp_double;
    j["tau_cycles"] = c.tau;
  }
  if (c.at_position) {
    j["at_position"] = true;
    j["sun_planet_stiffness_N_per_m"] = c.sp_k;
    j["ring_planet_stiffness_N_per_m"] = c.rp_k;
  }
  return j;
}

}  // namespace

void declare(OptionVisitor& v, ModalAppOptions& o) {
  v.visit(o.model_path, modelOption());
  v.visit(o.out, option("--out", "", "output folder"));
  v.visit(o.drum_speed_rpm, drumSpeedOption());
  v.visit(o.mesh_form,
          option("--mesh-form", "",
                 "mesh force as generalized or spatial forces (the finite-difference "
                 "stiffness, --stiffness fd, is taken from them; the analytic one does not "
                 "depend on it)")
              .oneOf({"generalized", "spatial"}));
  v.visit(o.figures, figuresOption());
  v.visit(o.stiffness, option("--stiffness", "",
                              "K from the force elements (analytic) or by finite differences (fd)")
                           .oneOf({"analytic", "fd"}));
  v.visit(o.orders, option("--orders", "",
                           "mesh-frequency orders K1:K2 of the Campbell diagram (auto: 1 to 10 % "
                           "above the highest mode at the operating speed)"));
  v.visit(o.speed_range, option("--speed-range", "",
                                "drum speed range of the Campbell diagram, LOW:HIGH as fractions "
                                "of the operating drum speed"));
  v.visit(o.phases,
          option("--phase", "cycles",
                 "also analyse the train with every planetary mesh at its stiffness at these "
                 "mesh-cycle positions (teeth passed, each in [0, 1)): conditions tau<value>")
              .range(0.0, 1.0)
              .separatedBy(',')
              .noDefault());
}

void checkOptions(const ModalAppOptions& o) {
  checkOutFolder(o.out);
}

int modalProgram(const ModalAppOptions& o) {
  // The output folder is this run's alone until it ends (src/sim/output_folder.h).
  OutputFolder folder(o.out, outputSetOf(ModalAppOptions::kName));
  const auto t0 = std::chrono::steady_clock::now();
  const auto [s_lo, s_hi] = parseRange("--speed-range", o.speed_range);
  if (s_lo <= 0) throw CLI::ValidationError("--speed-range", "LOW must be > 0");
  std::vector<std::string> warnings;
  Model model = loadModel(o.model_path, &warnings);
  for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  // --drum-speed moves the operating point of the Campbell diagram (the linearization does
  // not depend on it).
  if (o.drum_speed_rpm > 0) model.op.w_m = o.drum_speed_rpm / kRpmPerRadPerS * totalRatio(model);

  ModalOptions mo;
  mo.stiffness =
      o.stiffness == "fd" ? StiffnessMethod::FiniteDifference : StiffnessMethod::Analytic;
  mo.mesh_form = o.mesh_form == "spatial" ? MeshForceForm::Spatial : MeshForceForm::Generalized;
  for (std::size_t i = 0; i < o.phases.size(); ++i) {
    if (o.phases[i] >= 1.0)
      throw CLI::ValidationError(
          "--phase", "a position must be below 1 cycle, got " + shortestDecimal(o.phases[i]));
    for (std::size_t k = 0; k < i; ++k)
      if (o.phases[k] == o.phases[i])
        throw CLI::ValidationError("--phase",
                                   "position " + shortestDecimal(o.phases[i]) + " is given twice");
  }
  mo.phases = o.phases;
  const ModalResult r = analyzeModes(model, mo);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::string table = formatFrequencyTable(r);
  std::cout << "modal on " << model.name << " (" << model.planetary.N << " planets, "
            << r.coordinates.size() << " coordinates, " << r.conditions.size()
            << " meshing conditions, K " << o.stiffness << ", " << wall << " s)\n"
            << table;

  // Mode shapes of the two uniform conditions.
  for (const char* name : {"single", "double"}) {
    const std::size_t c = conditionIndex(r, name);
    std::cout << "Mode shapes, " << name
              << "-tooth contact: dominant coordinates, kinetic share (shape, largest "
                 "component +1):\n";
    for (std::size_t j = 0; j < r.modes[c].size(); ++j) {
      const ModeInfo& mi = r.modes[c][j];
      std::printf("  %2zu %8.1f Hz  %-12s", j, mi.f_hz, mi.kind.c_str());
      for (const std::string& d : mi.dominant) {
        const auto at = std::find(r.coordinates.begin(), r.coordinates.end(), d);
        const auto i = at - r.coordinates.begin();
        std::printf("  %s %.0f %% (%+.2f)", d.c_str(), 100 * mi.kinetic_share[i], mi.shape[i]);
      }
      std::printf("\n");
    }
  }

  // Participation of each mode in the outputs (per J^0.5 of modal energy) and its modal
  // damping ratio, for the two uniform conditions.
  const ParticipationResult pr = analyzeParticipation(model);
  for (const ConditionParticipation& cp : pr.conditions) {
    if (cp.condition.name != "single" && cp.condition.name != "double") continue;
    std::cout << "Participation, " << cp.condition.name
              << "-tooth contact: output amplitude with 1 J in the mode (unit per J^0.5), "
                 "modal damping ratio zeta:\n  mode        f, Hz   zeta";
    for (const std::string& name : pr.outputs) std::printf(" %10s", name.c_str());
    std::printf("\n");
    for (std::size_t m = 1; m < cp.f_hz.size(); ++m) {
      std::printf("  %4zu %12.1f %6.4f", m, cp.f_hz[m], cp.zeta[m]);
      for (double v : cp.per_root_joule[m]) std::printf(" %10.3g", v);
      std::printf("\n");
    }
  }

  // Campbell diagram.
  const double w_op = model.op.w_m / totalRatio(model);
  const double w_lo = s_lo * w_op, w_hi = s_hi * w_op;
  const double fm_op = meshFrequencyHz(model, w_op);
  double f_top = 0;
  for (const auto& modes : r.modes) f_top = std::max(f_top, modes.back().f_hz);
  int k1 = 1, k2 = static_cast<int>(std::ceil(kOrderMargin * f_top / fm_op));
  if (o.orders != "auto") {
    const auto [a, b] = parseRange("--orders", o.orders);
    k1 = static_cast<int>(a);
    k2 = static_cast<int>(b);
    if (k1 < 1 || k1 != a || k2 != b)
      throw CLI::ValidationError("--orders", "expected integers 1 <= K1 < K2, got " + o.orders);
  }
  const std::vector<Band> bands =
      campbellBands(r, meshFrequencyHz(model, w_lo), meshFrequencyHz(model, w_hi), fm_op, k1, k2);
  const std::vector<CampbellCrossing> crossings =
      campbellCrossings(r, model, {"single", "double"}, w_lo, w_hi, k1, k2);
  std::printf(
      "Campbell diagram: drum %.1f-%.1f r/min (operating %.1f r/min, f_mesh %.2f Hz there), "
      "orders %d-%d, %zu crossings (single and double contact)\n",
      w_lo * kRpmPerRadPerS, w_hi * kRpmPerRadPerS, w_op * kRpmPerRadPerS, fm_op, k1, k2,
      crossings.size());
  std::printf("  %-8s %-12s %-19s %-21s %s\n", "modes", "kind", "band (single-double)",
              "orders in speed range", "orders in the band at the operating speed");
  for (const Band& b : bands) {
    std::string ms = std::to_string(b.modes.front());
    if (b.modes.size() > 1) ms += "-" + std::to_string(b.modes.back());
    char band[64];
    std::snprintf(band, sizeof band, "%.4g-%.4g Hz", b.f_single, b.f_double);
    std::printf("  %-8s %-12s %-19s %-21s %s\n", ms.c_str(), b.kind.c_str(), band,
                orderRange(b.k_lo, b.k_hi).c_str(), orderRange(b.k_op_lo, b.k_op_hi).c_str());
  }

  // modes.json
  folder.prepare();
  std::filesystem::create_directories(o.out);
  nlohmann::json j;
  j["software"] = {{"name", "shearer-sim"}, {"version", SHEARER_VERSION}};
  j["scenario"] = {{"name", "modal"},
                   {"model", o.model_path},
                   {"stiffness", o.stiffness},
                   {"mesh_form", o.mesh_form},
                   {"wall_s", wall}};
  j["model"] = {{"name", model.name},         {"planets", model.planetary.N},
                {"z_s", model.planetary.z_s}, {"z_p", model.planetary.z_p},
                {"z_r", model.planetary.z_r}, {"total_ratio", totalRatio(model)}};
  j["coordinates"] = r.coordinates;
  j["conditions"] = nlohmann::json::array();
  for (const MeshCondition& c : r.conditions) j["conditions"].push_back(conditionJson(c));
  j["frequencies_hz"] = nlohmann::json::object();
  j["modes"] = nlohmann::json::object();
  for (std::size_t c = 0; c < r.conditions.size(); ++c) {
    nlohmann::json f = nlohmann::json::array(), ms = nlohmann::json::array();
    for (std::size_t m = 0; m < r.modes[c].size(); ++m) {
      const ModeInfo& mi = r.modes[c][m];
      f.push_back(mi.f_hz);
      ms.push_back({{"index", m},
                    {"f_hz", mi.f_hz},
                    {"kind", mi.kind},
                    {"shape", mi.shape},
                    {"kinetic_share", mi.kinetic_share},
                    {"dominant", mi.dominant}});
    }
    j["frequencies_hz"][r.conditions[c].name] = f;
    j["modes"][r.conditions[c].name] = ms;
  }
  nlohmann::json jp = {{"outputs", pr.outputs},
                       {"normalization",
                        "output amplitude when the mode alone holds 1 J (peak kinetic "
                        "energy), unit of the output per J^0.5"},
                       {"conditions", nlohmann::json::object()}};
  for (const ConditionParticipation& cp : pr.conditions)
    jp["conditions"][cp.condition.name] = {{"f_hz", cp.f_hz},
                                           {"zeta", cp.zeta},
                                           {"zeta_coupling", cp.zeta_coupling},
                                           {"per_root_joule", cp.per_root_joule}};
  j["participation"] = jp;
  nlohmann::json jb = nlohmann::json::array(), jc = nlohmann::json::array();
  for (const Band& b : bands)
    jb.push_back({{"modes", b.modes},
                  {"kind", b.kind},
                  {"f_single_hz", b.f_single},
                  {"f_double_hz", b.f_double},
                  {"f_mean_hz", b.f_mean},
                  {"f_min_hz", b.f_min},
                  {"f_max_hz", b.f_max},
                  {"orders_in_speed_range", {b.k_lo, b.k_hi}},
                  {"orders_at_operating_speed", {b.k_op_lo, b.k_op_hi}}});
  for (const CampbellCrossing& c : crossings)
    jc.push_back({{"mode", c.mode_index},
                  {"condition", c.condition},
                  {"order", c.order},
                  {"f_hz", c.f_hz},
                  {"drum_speed_rpm", c.w_d * kRpmPerRadPerS}});
  j["campbell"] = {{"drum_speed_operating_rpm", w_op * kRpmPerRadPerS},
                   {"drum_speed_range_rpm", {w_lo * kRpmPerRadPerS, w_hi * kRpmPerRadPerS}},
                   {"f_mesh_hz_per_rpm", meshFrequencyHz(model, 1.0 / kRpmPerRadPerS)},
                   {"f_mesh_operating_hz", fm_op},
                   {"orders", {k1, k2}},
                   {"bands", jb},
                   {"crossings", jc},
                   {"figure", o.figures ? "campbell.png" : ""}};
  std::ofstream(o.out + "/modes.json") << j.dump(1) << "\n";
  std::ofstream(o.out + "/table.txt") << table;

  // A figure that is not made is noted: the exit code is then kExitInternal.
  const bool drawn =
      o.figures &&
      runFigureScript("campbell.py", {"--", o.out + "/modes.json", o.out + "/campbell.png"}).made;
  std::cout << "results in " << o.out << "/ (modes.json, table.txt"
            << (drawn ? ", campbell.png" : "") << ")\n";
  return kExitCompleted;
}

}  // namespace shearer
