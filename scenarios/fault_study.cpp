// fault_study: a scheme run healthy and with a tooth fault, the fault's orders and current
// sidebands compared (src/app/fault_study_app.h).
#include "app/fault_study_app.h"

int main(int argc, char** argv) {
  using namespace shearer;
  FaultStudyOptions o;
  return optionsMain(argc, argv, o, nullptr, [&] { return faultStudyProgram(o); });
}
