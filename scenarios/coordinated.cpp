// coordinated: beyond the paper. Drum speed and haul speed adjusted together: the
// supervisor's load estimate removes the acceleration torque J_total dw/dt from the motor
// torque, picks the speed at which the load falls to the allowable value, and dips the haul
// speed during the acceleration just enough that load plus acceleration torque stay under
// the allowable torque (src/app/scheme_run.h).
#include "app/mains.h"
#include "video/video_extension.h"

int main(int argc, char** argv) {
  return shearer::coordinatedMain(argc, argv, shearer::makeVideoExtension);
}
