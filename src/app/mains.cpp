#include "app/mains.h"

#include "app/calibrate_app.h"
#include "app/compare_app.h"
#include "app/fault_study_app.h"
#include "app/mesh_stiffness_app.h"
#include "app/modal_app.h"
#include "app/motor_bench_app.h"
#include "app/scheme_run.h"
#include "app/sweep_app.h"

namespace shearer {
namespace {

/// The main() of an executable whose options `Options` carry run options and a video.
template <class Options>
int withVideo(int argc, char** argv, ExtensionFactory make, int (*program)(const Options&)) {
  Options o;
  const std::unique_ptr<RunExtension> video = make ? make() : nullptr;
  o.run.extension = video.get();
  return optionsMain(argc, argv, o, video.get(), [&] { return program(o); });
}

/// The main() of an executable without a video.
template <class Options>
int plain(int argc, char** argv, int (*program)(const Options&)) {
  Options o;
  return optionsMain(argc, argv, o, nullptr, [&] { return program(o); });
}

}  // namespace

int steadyCutMain(int argc, char** argv, ExtensionFactory video) {
  return withVideo(argc, argv, video, steadyCutProgram);
}
int scheme1Main(int argc, char** argv, ExtensionFactory video) {
  return withVideo(argc, argv, video, scheme1Program);
}
int scheme2Main(int argc, char** argv, ExtensionFactory video) {
  return withVideo(argc, argv, video, scheme2Program);
}
int coordinatedMain(int argc, char** argv, ExtensionFactory video) {
  return withVideo(argc, argv, video, coordinatedProgram);
}
int closedLoopMain(int argc, char** argv, ExtensionFactory video) {
  return withVideo(argc, argv, video, closedLoopProgram);
}
int compareMain(int argc, char** argv, ExtensionFactory video) {
  return withVideo(argc, argv, video, compareProgram);
}

int calibrateMain(int argc, char** argv) {
  return plain(argc, argv, calibrateProgram);
}
int faultStudyMain(int argc, char** argv) {
  return plain(argc, argv, faultStudyProgram);
}
int meshStiffnessMain(int argc, char** argv) {
  return plain(argc, argv, meshStiffnessProgram);
}
int modalMain(int argc, char** argv) {
  return plain(argc, argv, modalProgram);
}
int motorBenchMain(int argc, char** argv) {
  return plain(argc, argv, motorBenchProgram);
}

int sweepMain(int argc, char** argv) {
  SweepOptions o;
  CLI::App app{SweepOptions::kTitle};
  addOptions(app, o);
  CLI::App* merge = app.add_subcommand("merge", "join shard folders into one table");
  addOptions(*merge, o.merge);
  if (const int rc = parseOrExplain(app, argc, argv); rc >= 0) return rc;
  return guardedMain(SweepOptions::kName, [&] {
    return merge->parsed() ? sweepMergeProgram(o.merge) : sweepProgram(o);
  });
}

}  // namespace shearer
