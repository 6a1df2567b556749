#include "app/compare_app.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "app/scheme_run.h"
#include "sim/output_folder.h"

namespace shearer {

namespace {

struct SchemeColumn {
  std::string title;
  SchemeMetrics m;
  std::string dir;
};

std::string table(const std::vector<SchemeColumn>& cols) {
  std::ostringstream os;
  auto row = [&](const std::string& name,
                 const std::function<std::string(const SchemeMetrics&)>& f) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "| %-46s", name.c_str());
    os << buf;
    for (const auto& c : cols) {
      std::snprintf(buf, sizeof buf, "| %-22s", f(c.m).c_str());
      os << buf;
    }
    os << "|\n";
  };
  auto num = [](double v, const char* fmt) {
    char b[48];
    std::snprintf(b, sizeof b, fmt, v);
    return std::string(b);
  };
  {
    char buf[64];
    std::snprintf(buf, sizeof buf, "| %-46s", "quantity");
    os << buf;
    for (const auto& c : cols) {
      std::snprintf(buf, sizeof buf, "| %-22s", c.title.c_str());
      os << buf;
    }
    os << "|\n|" << std::string(47, '-');
    for (std::size_t i = 0; i < cols.size(); ++i) os << "|" << std::string(23, '-');
    os << "|\n";
  }
  auto one = [](const WindowedValue& w, int digits, double scale = 1.0) {
    return formatMetric(w, digits, scale, false);
  };
  auto pair = [&](const WindowedValue& a, const WindowedValue& b, int digits, double scale) {
    return one(a, digits, scale) + " / " + one(b, digits, scale);
  };
  auto diff = [&](const WindowedValue& a, const WindowedValue& b) {
    WindowedValue d = a.has() && b.has() ? WindowedValue{*a - *b, ""} : WindowedValue{};
    return d.has() ? num(*d, "%+.1f") : std::string("n/a");
  };
  row("adjusting time (s)", [&](const auto& m) { return one(m.t_adjust, 2); });
  row("i_rms before (A)", [&](const auto& m) { return one(m.i_before, 1); });
  row("i_rms after (A)", [&](const auto& m) { return one(m.i_after, 1); });
  row("i_rms peak during the change (A)", [&](const auto& m) { return one(m.i_peak, 1); });
  row("i_rms peak / allowable (%)",
      [&](const auto& m) { return one(m.i_peak, 1, m.I_allow > 0 ? 100 / m.I_allow : NAN); });
  row("i_rms peak - i_rms before (A)", [&](const auto& m) { return diff(m.i_peak, m.i_before); });
  row("time above allowable after start (s)",
      [&](const auto& m) { return one(m.time_above_allow, 2); });
  row("drum load M_d before (kN m)", [&](const auto& m) { return one(m.M_before, 1, 1e-3); });
  row("drum load M_d after (kN m)", [&](const auto& m) { return one(m.M_after, 1, 1e-3); });
  row("drum load ratio (Goktan prediction)", [&](const auto& m) {
    return one(m.load_ratio, 3) + " (" + one(m.load_ratio_predicted, 3) + ")";
  });
  row("drum shaft T_cd RMS fluct before/after (kN m)",
      [&](const auto& m) { return pair(m.Tcd_rms_before, m.Tcd_rms_after, 3, 1e-3); });
  row("mesh force F_sp1 mean before/after (kN)",
      [&](const auto& m) { return pair(m.F_before, m.F_after, 1, 1e-3); });
  row("mesh force F_sp1 RMS fluct before/after (kN)",
      [&](const auto& m) { return pair(m.F_rms_before, m.F_rms_after, 2, 1e-3); });
  // Open-loop verdict for the scheduled schemes; a supervised run gets the objective's.
  row("stable under current feedback (open loop)", [&](const auto& m) {
    if (m.closed_loop) return std::string("- (closed loop)");
    return std::string(!m.stable ? "no verdict" : *m.stable ? "yes" : "NO");
  });
  row("closed-loop objective reached", [&](const auto& m) {
    if (!m.closed_loop) return std::string("-");
    return std::string(!m.objective_reached ? "no verdict" : *m.objective_reached ? "yes" : "NO");
  });
  return os.str();
}

}  // namespace

void declare(OptionVisitor& v, CompareOptions& o) {
  declare(v, static_cast<SchemeOptions<kCompare>&>(o));
  v.visit(o.schemes,
          option("--schemes", "", "which schemes: a comma list of 1, 2, c")
              .check([](const std::string& text) {
                if (text.empty())
                  return std::string("no scheme given, expected a comma list of 1, 2, c");
                std::vector<std::string> seen;
                std::stringstream ss(text);
                std::string item;
                while (std::getline(ss, item, ',')) {
                  if (item != "1" && item != "2" && item != "c")
                    return "unknown scheme '" + item + "' in '" + text + "' (1, 2, c)";
                  if (std::find(seen.begin(), seen.end(), item) != seen.end())
                    return "scheme " + item + " is given twice in '" + text + "'";
                  seen.push_back(item);
                }
                if (text.back() == ',') return "'" + text + "' ends with a comma";
                return std::string();
              }));
}

int compareProgram(const CompareOptions& co) {
  const CommonOptions& o = co.run;
  const SchemeFlags& f = co.scheme;
  // The output folder is this run's alone until it ends (src/sim/output_folder.h).
  const OutputFolder folder(o.out, outputSetOf(CompareOptions::kName));
  std::vector<SchemeColumn> cols;
  bool stopped = false;
  std::stringstream ss(co.schemes);
  std::string item;
  while (std::getline(ss, item, ',')) {
    CommonOptions oi = o;
    SchemeColumn c;
    nlohmann::json sj;
    if (item == "1") {
      c.title = "scheme 1";
      oi.out = o.out + "/scheme1";
      sj = runScheme1(oi, f, &c.m, "scheme1");
    } else if (item == "2") {
      c.title = "scheme 2";
      oi.out = o.out + "/scheme2";
      sj = runScheme2(oi, f, &c.m, "scheme2");
    } else {
      c.title = "coordinated";
      oi.out = o.out + "/coordinated";
      sj = runCoordinated(oi, f, CoordinatedFlags{}, &c.m, "coordinated");
    }
    c.dir = oi.out;
    cols.push_back(c);
    // A scheme that stopped early ends the comparison: its table column holds only what
    // its windows allow, and no scheme after it runs.
    if (!sj["run"]["completed"].get<bool>()) {
      stopped = true;
      std::cerr << "compare: " << c.title << " stopped early; the comparison ends here\n";
      break;
    }
  }
  const std::string tab = table(cols);
  std::cout << "\n" << tab << "\n";
  for (const auto& c : cols) std::cout << c.title << ": " << c.m.verdict << "\n";
  auto writeFile = [](const std::string& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write " + path);
  };
  writeFile(o.out + "/compare.md", "# Scheme comparison\n\n" + tab);
  nlohmann::json j;
  j["software"] = {{"name", "shearer-sim"}, {"version", SHEARER_VERSION}};
  j["model"] = o.model_path;
  for (const auto& c : cols) j["schemes"][c.title] = {{"results", c.dir}, {"metrics", toJson(c.m)}};
  writeFile(o.out + "/compare.json", j.dump(2) + "\n");
  if (o.figures && cols.size() >= 2 && !stopped) {
    runFigureScript("compare_figures.py", {"--", cols[0].dir, cols[1].dir, o.out});
  }
  std::cout << "\ntable: " << o.out << "/compare.md, " << o.out << "/compare.json\n";
  // The figures each scheme's folder holds (none with --no-figures, or without matplotlib).
  for (const auto& c : cols) {
    std::size_t figures = 0;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(c.dir, ec)) {
      const std::string f = e.path().filename().string();
      if (f.rfind("fig_", 0) == 0 && e.path().extension() == ".png") ++figures;
    }
    if (figures > 0)
      std::cout << c.title << " figures: " << c.dir << "/fig_*.png (" << figures << ")\n";
  }
  return stopped ? kExitStopped : kExitCompleted;
}

}  // namespace shearer
