// What every scenario executable shares besides its command line (cli.h): the run glue of
// src/sim/run.h with the executables' own observers (the video and snapshot).
#pragma once

#include <vector>

#include "cli.h"
#include "sim/columns.h"
#include "sim/run.h"

namespace shearer {

/// The observers the flags ask for: the video and snapshot recorder when --video or
/// --snapshot is given (viz/video.h), otherwise none. Pass to runAndRecord().
std::vector<RunObserverFactory> scenarioObservers(const CommonOptions& o);

}  // namespace shearer
