// scheme2: the paper's scheme 2 on any model: settle, lower the haul speed to --haul-low,
// raise the motor (drum) speed by --rise %, restore the haul speed, each over --ramp-time
// (src/app/scheme_run.h).
#include "app/scheme_run.h"
#include "video/video_extension.h"

int main(int argc, char** argv) {
  using namespace shearer;
  Scheme2Options o;
  const std::unique_ptr<RunExtension> video = makeVideoExtension();
  o.run.extension = video.get();
  return optionsMain(argc, argv, o, video.get(), [&] { return scheme2Program(o); });
}
