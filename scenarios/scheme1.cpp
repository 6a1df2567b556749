// scheme1: the paper's scheme 1 on any model: settle, then raise the motor (drum) speed by
// --rise % over --ramp-time at constant haul speed (src/app/scheme_run.h).
#include "app/mains.h"
#include "video/video_extension.h"

int main(int argc, char** argv) {
  return shearer::scheme1Main(argc, argv, shearer::makeVideoExtension);
}
