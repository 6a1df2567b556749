// steady_cut: the model at the operating point its file declares, cutting at constant
// motor and haul speed for --duration (src/app/scheme_run.h).
#include "app/scheme_run.h"
#include "video/video_extension.h"

int main(int argc, char** argv) {
  using namespace shearer;
  SteadyCutOptions o;
  const std::unique_ptr<RunExtension> video = makeVideoExtension();
  o.run.extension = video.get();
  return optionsMain(argc, argv, o, video.get(), [&] { return steadyCutProgram(o); });
}
