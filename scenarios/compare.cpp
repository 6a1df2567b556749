// compare: scheme 1, scheme 2 and the coordinated scheme on one model, side by side
// (src/app/compare_app.h).
#include "app/mains.h"
#include "video/video_extension.h"

int main(int argc, char** argv) {
  return shearer::compareMain(argc, argv, shearer::makeVideoExtension);
}
