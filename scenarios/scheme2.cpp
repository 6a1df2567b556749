// scheme2: the paper's scheme 2 on any model: settle, lower the haul speed to --haul-low,
// raise the motor (drum) speed by --rise %, restore the haul speed, each over --ramp-time.
#include <iostream>

#include "scheme_common.h"
#include "sim/output_folder.h"

int main(int argc, char** argv) {
  using namespace shearer;
  CLI::App app{"scheme2: haul down, drum speed up, haul back (Liu, Qin & Liao 2017)"};
  CommonOptions o;
  SchemeFlags f;
  addCommonFlags(app, o, "scheme2", 6.0);
  addSchemeFlags(app, f);
  if (const int rc = parseOrExplain(app, argc, argv); rc >= 0) return rc;
  return guardedMain("scheme2", [&] {
    // The output folder is this run's alone until it ends (src/sim/output_folder.h).
    const OutputFolder folder(o.out, outputSetOf("scheme2"));
    SchemeMetrics m;
    const nlohmann::json j = runScheme2(o, f, &m);
    printMetrics("scheme 2", m);
    std::cout << "results in " << o.out << "/\n";
    return j["run"]["completed"].get<bool>() ? kExitCompleted : kExitStopped;
  });
}
