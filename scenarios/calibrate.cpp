// calibrate: fits named model parameters to measured steady drum torques
// (src/app/calibrate_app.h).
#include "app/mains.h"

int main(int argc, char** argv) {
  return shearer::calibrateMain(argc, argv);
}
