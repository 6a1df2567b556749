// closed_loop: the paper's Fig. 8 as a controller. The seam hardens at --t-harden; the
// supervisor watches the filtered RMS current against the allowable value and applies the
// chosen scheme. With scheme 1 and naive feedback it raises the speed reference while
// i_rms is above the allowable value.
//
// Why scheme 1 runs away (default model, rates in r/min/s): the hard-seam load alone needs
// about 1400-1410 r/min for i_rms to fall to 176 A (M_d ~ n^-2). While the speed rises at
// rate R the motor also supplies J_total dw/dt = 8.6 kg m^2 * R * 2 pi / 60, about 180 N m
// at R = 200, which the current shows as load; and the chip depth follows the speed only
// after one pick interval (0.67 s at 30 r/min), so the load falls late. The loop keeps
// raising for that interval: the overshoot is about R * 0.67 s + J R / (dT/dn), which at
// R = 200 r/min/s carries the speed past 1485 r/min, the limit. At R = 50 it settles near
// the required speed.
//
// The verdict of a closed-loop run is the control objective's: i_rms below the allowable
// value (less a margin) from some time on to the end, for at least the last second; with it
// the time above the allowable value, the peak, and whether the speed reference ran to its
// limit (scheme_common.h).
#include <cmath>
#include <iostream>

#include "forces/constants.h"
#include "scheme_common.h"

int main(int argc, char** argv) {
  using namespace shearer;
  CLI::App app{"closed_loop: the seam hardens and a current-feedback controller reacts"};
  CommonOptions o;
  SchemeFlags f;
  addCommonFlags(app, o, "closed_loop", 6.0);
  addSchemeFlags(app, f);
  std::string scheme = "1";
  double rate_rpm_s = 200;
  double t_harden = 1.0;
  double sigma_soft_MPa = 0, sigma_hard_MPa = 0;
  app.add_option("--scheme", scheme, "1: naive scheme 1, 2: scheme 2, c: coordinated")
      ->check(CLI::IsMember({"1", "2", "c"}))
      ->capture_default_str();
  app.add_option("--rate", rate_rpm_s,
                 "scheme 1: speed-reference rate while i_rms is high, r/min/s")
      ->check(CLI::Range(1.0, 5000.0))
      ->capture_default_str();
  app.add_option("--t-harden", t_harden, "time the seam hardens, s")
      ->check(CLI::Range(0.0, 600.0))
      ->capture_default_str();
  app.add_option("--sigma-soft", sigma_soft_MPa,
                 "tensile strength of the soft seam cut before --t-harden, MPa (0: the model's)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app.add_option("--sigma-hard", sigma_hard_MPa,
                 "tensile strength of the hard seam cut from --t-harden on, MPa (0: the model's)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  if (const int rc = parseOrExplain(app, argc, argv); rc >= 0) return rc;
  return guardedMain("closed_loop", [&] {
    SchemeMetrics m;
    double w_op = 0, w_required = 0;
    nlohmann::json j = runScheme(
        o, f,
        [&](const DriveTrain& t, double I_allow) {
          const Model& md = t.getModel();
          const Supervisor kind = scheme == "1"   ? Supervisor::NaiveScheme1
                                  : scheme == "2" ? Supervisor::NaiveScheme2
                                                  : Supervisor::Coordinated;
          w_op = md.op.w_m;
          const double sigma_soft =
              sigma_soft_MPa > 0 ? sigma_soft_MPa * 1e6 : md.coal.sigma_t_soft;
          const double sigma_hard =
              sigma_hard_MPa > 0 ? sigma_hard_MPa * 1e6 : md.coal.sigma_t_hard;
          // Speed at which the hard-seam load alone draws the allowable current: the load at
          // the operating point, referred to the motor, scaled as M ~ w^-2 to the torque the
          // allowable current carries (from the motor's rated point).
          const double T_hard =
              t.calcOperatingLoad() *
              (sigma_hard / (md.op.hard ? md.coal.sigma_t_hard : md.coal.sigma_t_soft)) /
              totalRatio(md);
          const double T_allow = md.motor.I_rated > 0 ? allowableTorque(t, I_allow) : T_hard;
          w_required = w_op * std::sqrt(T_hard / T_allow);
          Scenario sc =
              makeClosedLoop(md, kind, I_allow, rate_rpm_s * 2 * kPi / 60,
                             t.calcEquivalentInertia(), t_harden, f.rise_pct / 100, o.duration);
          sc.seam.front().sigma_t = sigma_soft;
          sc.seam.back().sigma_t = sigma_hard;
          return sc;
        },
        &m);
    if (!j["run"]["completed"].get<bool>()) {
      printMetrics("closed loop, scheme " + scheme, m);
      return kExitStopped;
    }
    const double rpm = kRpmPerRadPerS;
    const double n_final = j["statistics"]["n_m_rpm"]["max"].get<double>();
    const double n_limit = j["scenario"]["definition"]["supervisor"]["n_max_rpm"].get<double>();
    j["closed_loop"] = {
        {"scheme", scheme},
        {"rate_rpm_s", rate_rpm_s},
        {"n_required_rpm", w_required * rpm},
        {"n_max_reached_rpm", n_final},
        {"n_limit_rpm", n_limit},
        {"overshoot_rpm", n_final - w_required * rpm},
        {"objective_reached", m.objective_reached ? nlohmann::json(*m.objective_reached) : nullptr},
        {"runaway", m.speed_limit_reached},
        {"time_above_allowable_s",
         m.time_above_allow.has() ? nlohmann::json(*m.time_above_allow) : nullptr},
        {"i_rms_peak_A", m.i_peak.has() ? nlohmann::json(*m.i_peak) : nullptr},
        {"i_rms_final_A", m.i_after.has() ? nlohmann::json(*m.i_after) : nullptr},
        {"n_m_final_rpm", m.n_m_after.has() ? nlohmann::json(*m.n_m_after) : nullptr}};
    writeSummary(j, o);
    printMetrics("closed loop, scheme " + scheme, m);
    std::printf(
        "  speed the load requires   %8.1f r/min; highest reached %.1f r/min (limit %.0f)\n",
        w_required * rpm, n_final, n_limit);
    std::cout << "results in " << o.out << "/\n";
    return kExitCompleted;
  });
}
