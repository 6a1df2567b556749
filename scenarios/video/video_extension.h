// The video and snapshot of a run (viz/), the one piece of the scenario executables that sees
// viz/: the --video and --snapshot flags (viz/video_flags.h) and the observer that records
// the frames, handed to the run as a RunExtension (src/app/run_options.h), since src/ may not
// include viz/.
#pragma once

#include <memory>

#include "app/mains.h"

namespace shearer {

/// The video extension of an executable's run options; null when the project is built
/// without viz (SHEARER_BUILD_VIZ=OFF): the executable then offers no video flags.
std::unique_ptr<RunExtension> makeVideoExtension();

}  // namespace shearer
