// scheme1: the paper's scheme 1 on any model: settle, then raise the motor (drum) speed by
// --rise % over --ramp-time at constant haul speed (src/app/scheme_run.h).
#include "app/scheme_run.h"
#include "video/video_extension.h"

int main(int argc, char** argv) {
  using namespace shearer;
  Scheme1Options o;
  const std::unique_ptr<RunExtension> video = makeVideoExtension();
  o.run.extension = video.get();
  return optionsMain(argc, argv, o, video.get(), [&] { return scheme1Program(o); });
}
