// calibrate: fits named model parameters to measured steady drum torques
// (src/app/calibrate_app.h).
#include "app/calibrate_app.h"

int main(int argc, char** argv) {
  using namespace shearer;
  CalibrateOptions o;
  return optionsMain(argc, argv, o, nullptr, [&] { return calibrateProgram(o); });
}
