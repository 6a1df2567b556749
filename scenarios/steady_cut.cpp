// steady_cut: the model at the operating point its file declares, cutting at constant
// motor and haul speed for --duration (src/app/scheme_run.h).
#include "app/mains.h"
#include "video/video_extension.h"

int main(int argc, char** argv) {
  return shearer::steadyCutMain(argc, argv, shearer::makeVideoExtension);
}
