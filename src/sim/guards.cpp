#include "sim/guards.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

#include "forces/constants.h"
#include "forces/dtc_controller.h"

namespace shearer {
namespace {

/// Stator transient time constants a direct-on-line switch-on needs: e^-5 < 1 %.
constexpr double kStartupTimeConstants = 5.0;
/// Shortest start-up, s: one 50 Hz period.
constexpr double kStartupMin = 0.02;

template <typename... Args>
std::string fmt(const char* format, Args... args) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), format, args...);
  return buf;
}

// CPU time of the calling thread, s.
double threadCpuTime() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The mesh's module from its own geometry: r_b1 = (m z_1 / 2) cos alpha.
double meshModule(const GearMesh& mesh) {
  const GearMeshGeometry& g = mesh.getGeometry();
  return 2.0 * g.r_b1 / (g.z_1 * std::cos(g.alpha));
}

// The mesh's name ("sun-planet 1") is made only for a diagnosis: the check runs at every
// controller sample.
std::string checkOneMesh(const GearMesh& mesh, const SimTK::State& s, double fraction,
                         const char* kind, std::size_t number) {
  const double delta = mesh.calcDeflection(s);
  const double elastic = std::fabs(delta) - 0.5 * mesh.getLaw().backlash;
  const double module = meshModule(mesh);
  const double limit = fraction * module;
  if (!(elastic <= limit))
    return kind + std::to_string(number) + " mesh deflection " +
           fmt("%.4g um beyond +-%.4g um (%.2g of the module %.4g mm, plus half the backlash)",
               delta * 1e6, limit * 1e6, fraction, module * 1e3) +
           fmt(" at t = %.6g s", s.getTime());
  return {};
}

}  // namespace

GuardLimits defaultGuardLimits() {
  // flux_low 0.5: the machine's torque capability goes as psi^2, a quarter of its rating at
  // half the flux; the DTC holds |psi_s| within 2 % of its reference in the shipped scenarios
  // and the grid within the R_s i_s drop (under 10 % at starting current), so below half the
  // drive has lost its flux. flux_high 1.5: a real machine saturates long before (the model is
  // linear), so above it the controller or the integration has diverged. mesh_deflection 0.1 m: the
  // static deflection at the operating load is about 0.005 m (40 um on the full-scale sun-planet
  // mesh, m = 8 mm: 74 kN on 1.8e9 N/m), and a tooth pair stressed to its bending strength (Lewis,
  // 1 GPa, Y = 0.3) deflects about 0.025 m; 0.1 m is a broken or jumped tooth, where the linear
  // mesh law means nothing. stall 60 s and 100 x: the full model takes about 0.2 ms of CPU time per
  // 20 us controller sample, the interval between checks; an interval that takes a minute, or a
  // hundred times the mean, is a stall.
  return GuardLimits{};
}

double defaultOverspeed(const DriveTrain& train, const SimTK::State& s) {
  const double w_ref = std::fabs(train.getSpeedReference(s));
  return kOverspeedFactor * std::max(train.getModel().op.w_m, std::isfinite(w_ref) ? w_ref : 0.0);
}

std::string checkFiniteState(const SimTK::State& s) {
  if (!std::isfinite(s.getTime())) return "non-finite simulated time";
  const SimTK::Vector& y = s.getY();
  const int nq = s.getNQ(), nu = s.getNU();
  for (int i = 0; i < y.size(); ++i)
    if (!std::isfinite(y[i])) {
      const char* kind = i < nq ? "q" : i < nq + nu ? "u" : "z";
      const int index = i < nq ? i : i < nq + nu ? i - nq : i - nq - nu;
      return std::string("non-finite state ") + kind + "[" + std::to_string(index) +
             "] = " + fmt("%g at t = %.6g s", y[i], s.getTime());
    }
  return {};
}

std::string checkOverspeed(const DriveTrain& train, const SimTK::State& s, double limit) {
  const double w = train.getMotorSpeed(s);
  if (!(std::fabs(w) <= limit))
    return fmt("motor overspeed: n_m = %.6g r/min beyond the limit %.6g r/min at t = %.6g s",
               w * kRpmPerRadPerS, limit * kRpmPerRadPerS, s.getTime());
  return {};
}

double fluxReference(const DriveTrain& train, const SimTK::State& s) {
  if (const DtcInductionMotor* dtc = train.getDtcMotor()) {
    const DtcParams& d = dtc->getDtcParams();
    return calcFluxReference(d.psi_ref, d.w_base, train.getMotorSpeed(s));
  }
  const GridInductionMotor* m = train.getGridMotor();
  if (!m) return 0;
  const GridSupply& g = m->getGridSupply();
  if (!m->isSwitchedOn(s)) return 0;
  return g.calcWindingVoltagePeak() / (2 * kPi * g.f);
}

double fluxStartupTime(const DriveTrain& train) {
  const InductionMotorElement* m = train.getInductionMotor();
  if (!m) return 0;
  const InductionMachineParams& p = m->getMachineParams();
  const double tau = p.sigma() * p.L_s() / p.R_s;
  const double t_on = train.getGridMotor() ? train.getGridMotor()->getGridSupply().t_on : 0.0;
  return t_on + std::max(kStartupMin, kStartupTimeConstants * tau);
}

std::string checkStatorFlux(const DriveTrain& train, const SimTK::State& s, double flux_low,
                            double flux_high) {
  const InductionMotorElement* m = train.getInductionMotor();
  if (!m) return {};
  const double ref = fluxReference(train, s);
  if (!(ref > 0)) return {};
  const double psi = m->calcTrueFluxMagnitude(s);
  const double r = psi / ref;
  if (r < flux_low)
    return fmt("stator flux collapse: |psi_s| = %.4g Wb below %.4g Wb", psi, flux_low * ref) +
           fmt(" (%.2g of the reference %.4g Wb) at t = %.6g s", flux_low, ref, s.getTime());
  if (!(r <= flux_high))
    return fmt("stator flux runaway: |psi_s| = %.4g Wb above %.4g Wb", psi, flux_high * ref) +
           fmt(" (%.2g of the reference %.4g Wb) at t = %.6g s", flux_high, ref, s.getTime());
  return {};
}

std::string checkMeshDeflection(const DriveTrain& train, const SimTK::State& s, double fraction) {
  for (int n = 0; n < train.getNumPlanets(); ++n) {
    const auto k = static_cast<std::size_t>(n + 1);
    std::string why = checkOneMesh(train.getSunPlanetMesh(n), s, fraction, "sun-planet ", k);
    if (why.empty()) why = checkOneMesh(train.getRingPlanetMesh(n), s, fraction, "ring-planet ", k);
    if (!why.empty()) return why;
  }
  const auto& stages = train.getStageMeshes();
  for (std::size_t j = 0; j < stages.size(); ++j) {
    std::string why = checkOneMesh(*stages[j], s, fraction, "stage ", j + 1);
    if (!why.empty()) return why;
  }
  return {};
}

ProgressWatchdog::ProgressWatchdog(double stall_cpu_min, double stall_factor)
    : min_(stall_cpu_min), factor_(stall_factor) {}

std::string ProgressWatchdog::check(double t_sim, double cpu) {
  if (!started_) {
    started_ = true;
    last_sim_ = t_sim;
    last_cpu_ = cpu;
    return {};
  }
  const double gap = cpu - last_cpu_;
  const double limit = std::max(min_, gaps_ > 0 ? factor_ * sum_ / gaps_ : 0.0);
  std::string why;
  if (gap > limit)
    why =
        fmt("integrator stalled: %.3g s of simulated time took %.3g s of CPU time (limit %.3g s) "
            "before t = %.6g s",
            t_sim - last_sim_, gap, limit, t_sim);
  ++gaps_;
  sum_ += gap;
  last_sim_ = t_sim;
  last_cpu_ = cpu;
  return why;
}

RunGuards::RunGuards(const DriveTrain& train, const GuardLimits& limits)
    : train_(train),
      limits_(limits),
      flux_armed_at_(fluxStartupTime(train)),
      watchdog_(limits.stall_cpu_min, limits.stall_factor) {}

std::string RunGuards::check(const SimTK::State& s) {
  if (!reason_.empty()) return reason_;
  std::string why = checkFiniteState(s);
  if (why.empty()) {
    const double limit = limits_.overspeed > 0 ? limits_.overspeed : defaultOverspeed(train_, s);
    why = checkOverspeed(train_, s, limit);
  }
  if (why.empty() && train_.getInductionMotor()) {
    // Armed after the start-up, or at once if the machine starts magnetised.
    if (!flux_armed_) {
      const double ref = fluxReference(train_, s);
      const double psi = train_.getInductionMotor()->calcTrueFluxMagnitude(s);
      flux_armed_ =
          s.getTime() >= flux_armed_at_ ||
          (first_ && ref > 0 && psi >= limits_.flux_low * ref && psi <= limits_.flux_high * ref);
    }
    if (flux_armed_) why = checkStatorFlux(train_, s, limits_.flux_low, limits_.flux_high);
  }
  if (why.empty()) why = checkMeshDeflection(train_, s, limits_.mesh_deflection);
  // The thread's CPU clock is a system call (about 2 us, more than the other guards
  // together): the watchdog reads it at every kWatchdogEvery-th check only.
  if (why.empty() && checks_ % kWatchdogEvery == 0)
    why = watchdog_.check(s.getTime(), threadCpuTime());
  ++checks_;
  first_ = false;
  reason_ = why;
  return reason_;
}

}  // namespace shearer
