#include "app/calibrate_app.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <tuple>

#include "app/scheme_run.h"
#include "calibration/calibration.h"
#include "forces/constants.h"
#include "model/model_io.h"
#include "sim/output_folder.h"

namespace shearer {

namespace {

/// Points of the fitted curve over drum speed in fit.png, per haul speed and seam.
constexpr int kCurvePoints = 61;

std::string counted(std::size_t n, const std::string& noun, const std::string& plural) {
  return std::to_string(n) + " " + (n == 1 ? noun : plural);
}

std::string num(double v, int digits = 6) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  f.close();
  if (!f) throw std::runtime_error("cannot write " + path);
}

// The seam column of a point: its seam, its sigma_t in MPa, or the model's seam.
std::string seamCell(const Model& model, const TorquePoint& p) {
  if (std::isfinite(p.sigma_t)) return num(p.sigma_t / 1e6, 8);
  if (!p.seam.empty()) return p.seam;
  return model.op.hard ? "hard" : "soft";
}

std::string fitCsv(const Calibration& c) {
  const LeastSquaresFit& f = c.fit;
  std::string s = "point,line,drum_speed_rpm,haul_speed_m_min,";
  s += c.data.has_sigma_t ? "sigma_t_MPa" : "seam";
  s += ",measured_Nm,fitted_Nm,residual_Nm,relative_residual_pct\n";
  for (std::size_t i = 0; i < c.data.points.size(); ++i) {
    const TorquePoint& p = c.data.points[i];
    s += std::to_string(i + 1) + "," + std::to_string(p.line) + "," +
         num(p.drum_speed * kRpmPerRadPerS, 10) + "," + num(p.haul_speed * 60, 10) + "," +
         seamCell(c.model, p) + "," + num(f.measured[i], 10) + "," + num(f.predictions[i], 10) +
         "," + num(f.residuals[i], 10) + "," + num(100 * f.residuals[i] / f.measured[i], 10) + "\n";
  }
  return s;
}

std::string parametersCsv(const Calibration& c) {
  const LeastSquaresFit& f = c.fit;
  std::string s = "name,unit,initial,estimate,std_error,ci_low,ci_high\n";
  for (std::size_t j = 0; j < f.names.size(); ++j) {
    s += f.names[j] + "," + f.units[j] + "," + num(f.initial[j], 10) + "," +
         num(f.estimate[j], 10) + ",";
    if (f.intervalsDefined())
      s += num(f.std_error[j], 6) + "," + num(f.ci_low[j], 10) + "," + num(f.ci_high[j], 10);
    else
      s += "undefined,undefined,undefined";
    s += "\n";
  }
  return s;
}

// The fitted model's torque over the drum-speed span of the data, one curve per haul speed
// and seam (or sigma_t) of the data.
std::string curveCsv(const Calibration& c) {
  double lo = c.data.points.front().drum_speed, hi = lo;
  std::map<std::tuple<double, std::string, double>, TorquePoint> groups;
  for (const TorquePoint& p : c.data.points) {
    lo = std::min(lo, p.drum_speed);
    hi = std::max(hi, p.drum_speed);
    groups.emplace(std::make_tuple(p.haul_speed, p.seam, std::isfinite(p.sigma_t) ? p.sigma_t : 0),
                   p);
  }
  // 10 % beyond the data on either side, and some span when all points share one speed.
  const double margin = 0.1 * std::max(hi - lo, 0.5 * lo);
  lo = std::max(0.5 * lo, lo - margin);
  hi += margin;
  std::string s = "haul_speed_m_min,";
  s += c.data.has_sigma_t ? "sigma_t_MPa" : "seam";
  s += ",drum_speed_rpm,fitted_Nm\n";
  for (const auto& [key, p0] : groups) {
    TorquePoint p = p0;
    for (int k = 0; k < kCurvePoints; ++k) {
      p.drum_speed = lo + (hi - lo) * k / (kCurvePoints - 1);
      s += num(p.haul_speed * 60, 10) + "," + seamCell(c.model, p) + "," +
           num(p.drum_speed * kRpmPerRadPerS, 10) + "," + num(predictDrumTorque(c.model, p), 10) +
           "\n";
    }
  }
  return s;
}

nlohmann::json summaryJson(const Calibration& c, const std::string& model_path,
                           const std::string& law) {
  const LeastSquaresFit& f = c.fit;
  nlohmann::json j;
  j["executable"] = "calibrate";
  j["software"] = {{"name", "shearer-sim"}, {"version", SHEARER_VERSION}};
  j["model"] = model_path;
  j["data"] = c.data.file;
  j["data_comments"] = c.data.comments;
  if (!law.empty()) j["cutting_law"] = law;
  j["points"] = f.points;
  j["degrees_of_freedom"] = f.dof;
  j["ssr_N2m2"] = f.ssr;
  j["rms_residual_Nm"] = f.rms_residual;
  j["converged"] = f.converged;
  j["stopped_by"] = f.stopped_by;
  j["iterations"] = f.iterations;
  j["confidence"] = f.confidence;
  if (f.intervalsDefined()) {
    j["s2_N2m2"] = f.s2;
    j["t_quantile"] = f.t_quantile;
  } else {
    j["intervals"] =
        "undefined: " + counted(static_cast<std::size_t>(f.points), "point", "points") + " for " +
        counted(f.names.size(), "parameter", "parameters") + " leave 0 degrees of freedom";
  }
  nlohmann::json params = nlohmann::json::array();
  for (std::size_t a = 0; a < f.names.size(); ++a) {
    nlohmann::json p = {{"name", f.names[a]},
                        {"element", c.parameters[a].element},
                        {"attribute", c.parameters[a].attribute},
                        {"unit", f.units[a]},
                        {"initial", f.initial[a]},
                        {"estimate", f.estimate[a]}};
    if (f.intervalsDefined()) {
      p["std_error"] = f.std_error[a];
      p["ci_low"] = f.ci_low[a];
      p["ci_high"] = f.ci_high[a];
      nlohmann::json corr = nlohmann::json::array();
      const std::size_t n = f.names.size();
      for (std::size_t b = 0; b < n; ++b)
        corr.push_back(f.covariance[a * n + b] / (f.std_error[a] * f.std_error[b]));
      p["correlation"] = corr;
    }
    params.push_back(p);
  }
  j["parameters"] = params;
  return j;
}

}  // namespace

void declare(OptionVisitor& v, CalibrateOptions& o) {
  v.visit(o.model_path, option("--model", "", "model file (URDF with shearer: extensions)"));
  v.visit(o.data_path,
          option("--data", "",
                 "CSV of drum_speed_rpm,haul_speed_m_min,drum_torque_Nm[,seam|sigma_t_MPa]")
              .mandatory()
              .noDefault());
  v.visit(o.names, option("--fit", "",
                          "parameters to fit, comma-separated (element.attribute or a "
                          "unique attribute name, e.g. sigma_t_hard,power_exponent)")
                       .mandatory()
                       .separatedBy(',')
                       .noDefault());
  v.visit(o.law, option("--law", "", "cutting law of the drum for the fit (drum.cutting_law)")
                     .oneOf({"goktan", "evans", "power"})
                     .noDefault());
  v.visit(
      o.confidence,
      option("--confidence", "", "confidence level of the intervals").decimal().range(0.5, 0.9999));
  v.visit(o.out, option("--out", "", "output folder (created)"));
  v.visit(o.figures, option("--no-figures", "", "do not draw fit.png"));
}

void checkOptions(const CalibrateOptions&) {}

int calibrateProgram(const CalibrateOptions& o) {
  const std::string& out = o.out;
  const std::string& law = o.law;
  const double confidence = o.confidence;
  const bool figures = o.figures;
  // The output folder is this run's alone until it ends (src/sim/output_folder.h).
  OutputFolder folder(out, outputSetOf(CalibrateOptions::kName));
  std::vector<std::string> warnings;
  Model model = loadModel(o.model_path, &warnings);
  for (const std::string& w : warnings) std::cerr << "warning: " << w << "\n";
  if (!law.empty()) setModelChoice(model, "drum.cutting_law", law);
  const TorqueData data = readTorqueData(o.data_path);
  if (std::filesystem::exists(out) && !std::filesystem::is_directory(out))
    throw InputError("--out " + out + " is a file, expected a folder");
  LeastSquaresOptions opt;
  opt.confidence = confidence;
  const Calibration c = calibrateModel(model, data, o.names, opt);
  folder.prepare();
  std::filesystem::create_directories(out);
  writeFile(out + "/calibrated.urdf", calibratedModelText(c));
  writeFile(out + "/fit.csv", fitCsv(c));
  writeFile(out + "/parameters.csv", parametersCsv(c));
  writeFile(out + "/curve.csv", curveCsv(c));
  writeFile(out + "/summary.json", summaryJson(c, o.model_path, law).dump(2) + "\n");
  const LeastSquaresFit& f = c.fit;
  std::cout << "calibrate " << model.name << " to " << data.file << ": "
            << counted(static_cast<std::size_t>(f.points), "point", "points") << ", "
            << counted(f.names.size(), "parameter", "parameters") << ", "
            << counted(static_cast<std::size_t>(f.dof), "degree of freedom", "degrees of freedom")
            << "; " << (f.converged ? "converged" : "NOT converged") << " (" << f.stopped_by << ", "
            << f.iterations << " iterations)\n";
  for (std::size_t j = 0; j < f.names.size(); ++j) {
    std::cout << "  " << f.names[j] << " = " << num(f.estimate[j])
              << (f.units[j] == "-" ? "" : " " + f.units[j]) << " (start " << num(f.initial[j])
              << ")";
    if (f.intervalsDefined())
      std::cout << ", std error " << num(f.std_error[j], 3) << ", " << num(100 * confidence, 4)
                << " % interval [" << num(f.ci_low[j]) << ", " << num(f.ci_high[j]) << "]";
    std::cout << "\n";
  }
  if (!f.intervalsDefined())
    std::cout << "  an exact fit: confidence intervals undefined (0 degrees of freedom)\n";
  std::cout << "  RMS residual " << num(f.rms_residual, 4) << " N m\n";
  if (figures) runFigureScript("calibration_fit.py", {"--", out});
  std::cout << "results in " << out << "/ (calibrated.urdf, fit.csv, parameters.csv, "
            << "curve.csv, summary.json" << (figures ? ", fit.png" : "") << ")\n";
  return f.converged ? kExitCompleted : kExitStopped;
}

}  // namespace shearer
