// coordinated: beyond the paper. Drum speed and haul speed adjusted together: the
// supervisor's load estimate removes the acceleration torque J_total dw/dt from the motor
// torque, picks the speed at which the load falls to the allowable value, and dips the haul
// speed during the acceleration just enough that load plus acceleration torque stay under
// the allowable torque.
#include <cmath>
#include <iostream>

#include "forces/constants.h"
#include "scheme_common.h"

int main(int argc, char** argv) {
  using namespace shearer;
  CLI::App app{"coordinated: drum and haul speed adjusted together (beyond the paper)"};
  CommonOptions o;
  SchemeFlags f;
  addCommonFlags(app, o, "coordinated", 6.0);
  addSchemeFlags(app, f);
  double rate_rpm_s = 0;
  app.add_option("--rate", rate_rpm_s, "speed-reference rate, r/min/s (0: scheme 1's)")
      ->check(CLI::Range(0.0, 5000.0))
      ->capture_default_str();
  if (const int rc = parseOrExplain(app, argc, argv); rc >= 0) return rc;
  return guardedMain("coordinated", [&] {
    SchemeMetrics m;
    const nlohmann::json j = runScheme(
        o, f,
        [&](const DriveTrain& t, double I_allow) {
          const double w0 = t.getModel().op.w_m;
          const double rate =
              rate_rpm_s > 0 ? rate_rpm_s * 2 * kPi / 60 : f.rise_pct / 100 * w0 / f.ramp_s;
          return makeCoordinated(t.getModel(), I_allow, rate, t.calcEquivalentInertia(), f.t_change,
                                 f.rise_pct / 100, o.duration);
        },
        &m);
    printMetrics("coordinated", m);
    std::cout << "results in " << o.out << "/\n";
    return j["run"]["completed"].get<bool>() ? kExitCompleted : kExitStopped;
  });
}
