// fault_study: a scheme run healthy and with a tooth fault, the fault's orders and current
// sidebands compared (src/app/fault_study_app.h).
#include "app/mains.h"

int main(int argc, char** argv) {
  return shearer::faultStudyMain(argc, argv);
}
