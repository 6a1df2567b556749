// scheme1: the paper's scheme 1 on any model: settle, then raise the motor (drum) speed by
// --rise % over --ramp-time at constant haul speed.
#include <iostream>

#include "scheme_common.h"
#include "sim/output_folder.h"

int main(int argc, char** argv) {
  using namespace shearer;
  CLI::App app{"scheme1: raise the drum speed at constant haul speed (Liu, Qin & Liao 2017)"};
  CommonOptions o;
  SchemeFlags f;
  addCommonFlags(app, o, "scheme1", 6.0);
  addSchemeFlags(app, f);
  removeFlags(app, {"--haul-low"});  // scheme 2's reduced haul speed
  if (const int rc = parseOrExplain(app, argc, argv); rc >= 0) return rc;
  return guardedMain("scheme1", [&] {
    // The output folder is this run's alone until it ends (src/sim/output_folder.h).
    const OutputFolder folder(o.out, outputSetOf("scheme1"));
    SchemeMetrics m;
    const nlohmann::json j = runScheme1(o, f, &m);
    printMetrics("scheme 1", m);
    std::cout << "results in " << o.out << "/\n";
    return j["run"]["completed"].get<bool>() ? kExitCompleted : kExitStopped;
  });
}
