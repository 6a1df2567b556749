// scheme2: the paper's scheme 2 on any model: settle, lower the haul speed to --haul-low,
// raise the motor (drum) speed by --rise %, restore the haul speed, each over --ramp-time
// (src/app/scheme_run.h).
#include "app/mains.h"
#include "video/video_extension.h"

int main(int argc, char** argv) {
  return shearer::scheme2Main(argc, argv, shearer::makeVideoExtension);
}
