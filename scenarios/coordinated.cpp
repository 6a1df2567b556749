// coordinated: beyond the paper. Drum speed and haul speed adjusted together: the
// supervisor's load estimate removes the acceleration torque J_total dw/dt from the motor
// torque, picks the speed at which the load falls to the allowable value, and dips the haul
// speed during the acceleration just enough that load plus acceleration torque stay under
// the allowable torque.
#include <iostream>

#include "scheme_common.h"
#include "sim/output_folder.h"

int main(int argc, char** argv) {
  using namespace shearer;
  CLI::App app{"coordinated: drum and haul speed adjusted together (beyond the paper)"};
  CommonOptions o;
  SchemeFlags f;
  addCommonFlags(app, o, "coordinated", 6.0);
  addSchemeFlags(app, f);
  removeFlags(app, {"--haul-low"});  // scheme 2's reduced haul speed
  CoordinatedFlags c;
  addCoordinatedFlags(app, c);
  if (const int rc = parseOrExplain(app, argc, argv); rc >= 0) return rc;
  return guardedMain("coordinated", [&] {
    // The output folder is this run's alone until it ends (src/sim/output_folder.h).
    const OutputFolder folder(o.out, outputSetOf("coordinated"));
    SchemeMetrics m;
    const nlohmann::json j = runCoordinated(o, f, c, &m);
    printMetrics("coordinated", m);
    std::cout << "results in " << o.out << "/\n";
    return j["run"]["completed"].get<bool>() ? kExitCompleted : kExitStopped;
  });
}
