#include "analysis/run_diagnostics.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "analysis/current_signature.h"
#include "analysis/order_tracking.h"
#include "forces/constants.h"
#include "model/gear_geometry.h"
#include "sim/format.h"

namespace shearer {
namespace {

// The supply line is searched within this distance of p n_m / 60, Hz: the slip of an
// induction motor keeps the stator frequency within a few per cent of it.
constexpr double kSupplySearchHz = 5;
// Orders below this are the mean and the slow drift of the signal, not a shaft order.
constexpr double kLowestOrder = 0.5;
// The strongest orders reported in summary.json.
constexpr int kTopOrders = 5;
// Sidebands reported on each side of the supply line per characteristic frequency.
constexpr int kSidebands = 2;
// Bins between a sideband and the supply line below which the two search windows overlap.
constexpr int kUnresolvedBins = 4;

std::string speedColumn(const std::string& shaft) {
  return shaft == "motor" ? "n_m_rpm" : "n_d_rpm";
}

// The rows with t >= t_from of a trace.
std::vector<double> tail(const std::vector<double>& x, std::size_t from) {
  return std::vector<double>(x.begin() + static_cast<std::ptrdiff_t>(from), x.end());
}

// The shaft angle by the trapezoidal rule from its speed in r/min, rad.
std::vector<double> angleOf(const std::vector<double>& t, const std::vector<double>& rpm) {
  std::vector<double> theta(t.size(), 0.0);
  for (std::size_t i = 1; i < t.size(); ++i)
    theta[i] = theta[i - 1] + 0.5 * (rpm[i] + rpm[i - 1]) * kRadPerSPerRpm * (t[i] - t[i - 1]);
  return theta;
}

double mean(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return x.empty() ? 0.0 : s / static_cast<double>(x.size());
}

void writeCsv(const std::string& path, const std::string& header,
              const std::vector<std::vector<double>>& rows) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f.precision(9);
  f << header << "\n";
  for (const auto& r : rows) {
    for (std::size_t j = 0; j < r.size(); ++j) f << (j ? "," : "") << r[j];
    f << "\n";
  }
}

// The orders of the planetary stage per revolution of the shaft: the mesh (z_r per carrier
// revolution with the ring held), a planet's and the sun's rotation relative to the carrier,
// and the planets passing a point of the ring.
nlohmann::json referenceOrders(const Model& m, const std::string& shaft) {
  const PlanetaryParams& p = m.planetary;
  const double per_drum = shaft == "motor" ? 1.0 / std::abs(totalRatio(m)) : 1.0;
  return {{"mesh", p.z_r * per_drum},
          {"planet_rotation", static_cast<double>(p.z_r) / p.z_p * per_drum},
          {"sun_rotation", static_cast<double>(p.z_r) / p.z_s * per_drum},
          {"planet_pass", p.N * per_drum}};
}

const std::vector<ToothFaultParams>& watchedFaults(const Model& m, const RunDiagnosticsOptions& o) {
  return o.faults.empty() ? m.planetary.faults : o.faults;
}

nlohmann::json orderPart(const RecordedRun& rec, const Model& m, const RunDiagnosticsOptions& o,
                         const std::string& out, std::size_t from) {
  nlohmann::json j = {{"shaft", o.order_shaft},
                      {"signal", o.order_signal},
                      {"samples_per_rev", o.samples_per_rev},
                      {"reference_orders", referenceOrders(m, o.order_shaft)}};
  const std::vector<double> t = tail(rec.t, from);
  const std::vector<double> theta = angleOf(t, tail(rec.trace(speedColumn(o.order_shaft)), from));
  AngleResampled r;
  try {
    r = resampleAtAngle(t, tail(rec.trace(o.order_signal), from), theta, o.samples_per_rev);
  } catch (const std::invalid_argument& e) {
    j["skipped"] = e.what();
    return j;
  }
  OrderSpectrumOptions so;
  so.remove_mean = true;
  so.max_order = 0.5 * o.samples_per_rev;
  const OrderSpectrum sp = orderSpectrum(r.x, o.samples_per_rev, so);
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < sp.order.size(); ++k) rows.push_back({sp.order[k], sp.amp[k]});
  writeCsv(out + "/order_spectrum.csv", "order," + o.order_signal + "_amplitude", rows);
  j["revolutions"] = sp.revolutions;
  j["order_resolution"] = sp.d_order;
  // The strongest local maxima above the lowest order.
  std::vector<std::pair<double, double>> peaks;
  for (std::size_t k = 1; k + 1 < sp.amp.size(); ++k)
    if (sp.order[k] >= kLowestOrder && sp.amp[k] >= sp.amp[k - 1] && sp.amp[k] > sp.amp[k + 1])
      peaks.push_back({sp.amp[k], sp.order[k]});
  std::sort(peaks.rbegin(), peaks.rend());
  nlohmann::json top = nlohmann::json::array();
  for (std::size_t k = 0; k < peaks.size() && k < static_cast<std::size_t>(kTopOrders); ++k)
    top.push_back({{"order", peaks[k].second}, {"amplitude", peaks[k].first}});
  j["strongest_orders"] = top;
  const std::vector<FaultSignature> sigs = faultSignatures(m.planetary, watchedFaults(m, o));
  if (!sigs.empty()) {
    const double per_shaft = o.order_shaft == "motor" ? 1.0 / std::abs(totalRatio(m)) : 1.0;
    nlohmann::json fo = nlohmann::json::object();
    for (const FaultSignature& sig : sigs) {
      nlohmann::json list = nlohmann::json::array();
      for (int k = 1; k <= faultHarmonics(m.planetary, sig.order); ++k) {
        const double target = k * sig.order * per_shaft;
        nlohmann::json e = {{"k", k}, {"order_expected", target}};
        if (const std::optional<OrderPeak> pk =
                peakNearOrder(sp.order, sp.amp, sp.d_order, target)) {
          e["order"] = pk->order;
          e["amplitude"] = pk->amplitude;
        } else {
          e["not_resolved"] = "outside the analysed orders";
        }
        list.push_back(e);
      }
      fo[sig.name] = {{"order", sig.order * per_shaft}, {"harmonics", list}};
    }
    j["fault_orders"] = fo;
  }

  OrderMapOptions mo;
  mo.frame_revs = o.frame_revs;
  mo.remove_mean = true;
  mo.max_order = so.max_order;
  try {
    const OrderMap map = orderMap(r, mo);
    rows.clear();
    for (std::size_t f = 0; f < map.t.size(); ++f)
      for (std::size_t k = 0; k < map.order.size(); ++k)
        rows.push_back({map.t[f], map.speed_rev_s[f], map.order[k], map.amp[f][k]});
    writeCsv(out + "/order_map.csv", "t_s,speed_rev_s,order," + o.order_signal + "_amplitude",
             rows);
    j["order_map_frames"] = map.t.size();
  } catch (const std::invalid_argument& e) {
    j["order_map_skipped"] = e.what();
  }
  return j;
}

nlohmann::json currentPart(const RecordedRun& rec, const Model& m, const RunDiagnosticsOptions& o,
                           const std::string& out, std::size_t from) {
  nlohmann::json j;
  const std::vector<double> t = tail(rec.t, from);
  if (t.size() < 3) {
    j["skipped"] = "fewer than 3 output rows after the settling time";
    return j;
  }
  const double fs = static_cast<double>(t.size() - 1) / (t.back() - t.front());
  const std::vector<double> i = tail(rec.trace("i_a_A"), from);
  const double f_guess = m.motor.p * mean(tail(rec.trace("n_m_rpm"), from)) / 60.0;
  CurrentSpectrumOptions co;
  co.half_band_hz = o.current_half_band_hz;
  co.window_s = static_cast<double>(t.size()) / fs;
  try {
    // The supply line: the strongest bin near p n_m / 60; then the spectrum around it.
    const CurrentSpectrum first = currentSpectrum(i, fs, f_guess, co);
    double f_s = f_guess, best = -1;
    for (std::size_t k = 0; k < first.f.size(); ++k)
      if (std::abs(first.f[k] - f_guess) <= kSupplySearchHz && first.amp_A[k] > best) {
        best = first.amp_A[k];
        f_s = first.f[k];
      }
    const CurrentSpectrum cs = currentSpectrum(i, fs, f_s, co);
    std::vector<std::vector<double>> rows;
    for (std::size_t k = 0; k < cs.f.size(); ++k) rows.push_back({cs.f[k], cs.amp_A[k], cs.db[k]});
    writeCsv(out + "/current_spectrum.csv", "f_Hz,amp_A,dB", rows);
    j["window_s"] = co.window_s;
    j["resolution_Hz"] = cs.df;
    j["supply_Hz"] = cs.supply_f;
    j["supply_amp_A"] = cs.supply_amp_A;
    const double f_c = mean(tail(rec.trace("n_d_rpm"), from)) / 60.0;
    const PlanetaryParams& p = m.planetary;
    std::vector<std::pair<std::string, double>> fault = {
        {"carrier_rotation", f_c},
        {"planet_rotation", f_c * p.z_r / p.z_p},
        {"mesh", f_c * p.z_r},
    };
    std::vector<int> counts(fault.size(), kSidebands);
    for (const FaultSignature& sig : faultSignatures(p, watchedFaults(m, o))) {
      // Every harmonic of the fault order the band holds (up to twice the mesh order).
      fault.push_back({"fault_" + sig.name, f_c * sig.order});
      const double f = f_c * sig.order;
      counts.push_back(f > 0 ? std::min(faultHarmonics(p, sig.order),
                                        std::max(1, static_cast<int>(co.half_band_hz / f)))
                             : 1);
    }
    nlohmann::json sb = nlohmann::json::object();
    for (std::size_t n = 0; n < fault.size(); ++n) {
      const auto& [name, f] = fault[n];
      nlohmann::json list = nlohmann::json::array();
      for (const Sideband& s : sidebands(cs, cs.supply_f, f, counts[n])) {
        nlohmann::json e = {{"k", s.k}, {"f_expected_Hz", s.f_expected}, {"in_band", s.in_band}};
        // A sideband whose search window (+-2 bins) reaches the supply line's (+-2 bins)
        // would read the supply line itself: not resolved at this window length.
        const bool resolved = std::abs(s.k * f) > kUnresolvedBins * cs.df;
        if (!resolved)
          e["not_resolved"] = "closer to the supply line than " + std::to_string(kUnresolvedBins) +
                              " bins; a longer run resolves it";
        if (resolved && s.in_band && s.f && s.amp_A && s.db) {
          e["f_Hz"] = *s.f;
          e["amp_A"] = *s.amp_A;
          e["dB"] = *s.db;
        }
        list.push_back(e);
      }
      sb[name] = {{"f_Hz", f}, {"sidebands", list}};
    }
    j["sidebands"] = sb;
  } catch (const std::invalid_argument& e) {
    j["skipped"] = e.what();
  }
  return j;
}

}  // namespace

std::vector<FaultSignature> faultSignatures(const PlanetaryParams& p,
                                            const std::vector<ToothFaultParams>& faults) {
  std::vector<FaultSignature> out;
  const std::pair<FaultGear, const char*> gears[] = {{FaultGear::Sun, "sun_tooth"},
                                                     {FaultGear::Planet, "planet_tooth"},
                                                     {FaultGear::Ring, "ring_tooth"}};
  for (const auto& [gear, name] : gears)
    for (const ToothFaultParams& f : faults)
      if (f.gear == gear) {
        out.push_back({name, gear, faultOrder(p, gear)});
        break;
      }
  return out;
}

int faultHarmonics(const PlanetaryParams& p, double order) {
  return std::max(1, static_cast<int>(std::floor(2.0 * p.z_r / order + 1e-9)));
}

std::optional<OrderPeak> peakNearOrder(const std::vector<double>& order,
                                       const std::vector<double>& amp, double d_order,
                                       double target) {
  std::optional<OrderPeak> best;
  if (order.empty() || !(d_order > 0) || target > order.back() + d_order) return best;
  for (std::size_t k = 0; k < order.size(); ++k)
    if (std::abs(order[k] - target) <= d_order && (!best || amp[k] > best->amplitude))
      best = OrderPeak{order[k], amp[k]};
  return best;
}

std::vector<std::string> runDiagnosticsTraces(const RunDiagnosticsOptions& o) {
  std::vector<std::string> names;
  auto add = [&](const std::string& n) {
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  };
  if (!o.order_shaft.empty()) {
    add(speedColumn(o.order_shaft));
    add(o.order_signal);
  }
  if (o.current) {
    add("i_a_A");
    add("n_m_rpm");
    add("n_d_rpm");
  }
  return names;
}

void validateRunDiagnostics(const RunDiagnosticsOptions& o) {
  if (!o.order_shaft.empty() && o.order_shaft != "drum" && o.order_shaft != "motor")
    throw std::invalid_argument("order tracking: --orders must be drum or motor, got '" +
                                o.order_shaft + "'");
  if (o.samples_per_rev < 4)
    throw std::invalid_argument("order tracking: samples per revolution must be >= 4, got " +
                                std::to_string(o.samples_per_rev));
  if (!(o.frame_revs > 0))
    throw std::invalid_argument("order tracking: the order map's frame must be > 0 rev");
  if (!(o.current_half_band_hz > 0))
    throw std::invalid_argument("current signature: the half band must be > 0 Hz");
}

std::string runDiagnosticsProblem(const RunDiagnosticsOptions& o, const Model& model,
                                  double output_rate_hz, double max_speed_factor) {
  validateRunDiagnostics(o);
  const double n_motor_rev_s = max_speed_factor * model.op.w_m / (2 * kPi);
  if (!o.order_shaft.empty()) {
    const double f_rev =
        o.order_shaft == "motor" ? n_motor_rev_s : n_motor_rev_s / totalRatio(model);
    const double needed = o.samples_per_rev * f_rev;
    if (output_rate_hz < needed)
      return "--orders " + o.order_shaft + " with " + std::to_string(o.samples_per_rev) +
             " samples per revolution analyses orders up to " +
             shortNumber(0.5 * o.samples_per_rev) + ", " + shortNumber(0.5 * needed) +
             " Hz at the shaft's highest speed of " + shortNumber(60 * f_rev) +
             " r/min: that needs --output-rate of at least " + shortNumber(std::ceil(needed)) +
             " Hz (given " + shortNumber(output_rate_hz) +
             " Hz), or fewer samples per revolution (--order-samples)";
  }
  if (o.current) {
    const double f_top = model.motor.p * n_motor_rev_s + o.current_half_band_hz;
    if (output_rate_hz <= 2 * f_top)
      return "--current-signature analyses the stator current up to " + shortNumber(f_top) +
             " Hz (the supply frequency at the highest motor speed plus the half band of " +
             shortNumber(o.current_half_band_hz) + " Hz): that needs --output-rate above " +
             shortNumber(2 * f_top) + " Hz (given " + shortNumber(output_rate_hz) + " Hz)";
  }
  return "";
}

nlohmann::json writeRunDiagnostics(const RecordedRun& rec, const Model& model,
                                   const RunDiagnosticsOptions& o, const std::string& out_dir,
                                   double t_from) {
  validateRunDiagnostics(o);
  std::size_t from = 0;
  while (from < rec.t.size() && rec.t[from] < t_from) ++from;
  nlohmann::json j = nlohmann::json::object();
  j["from_s"] = t_from;
  if (!o.order_shaft.empty()) j["orders"] = orderPart(rec, model, o, out_dir, from);
  if (o.current) j["current_signature"] = currentPart(rec, model, o, out_dir, from);
  return j;
}

}  // namespace shearer
