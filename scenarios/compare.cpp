// compare: scheme 1, scheme 2 and the coordinated scheme on one model, side by side
// (src/app/compare_app.h).
#include "app/compare_app.h"
#include "video/video_extension.h"

int main(int argc, char** argv) {
  using namespace shearer;
  CompareOptions o;
  const std::unique_ptr<RunExtension> video = makeVideoExtension();
  o.run.extension = video.get();
  return optionsMain(argc, argv, o, video.get(), [&] { return compareProgram(o); });
}
