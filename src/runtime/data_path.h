// Where a program finds the project's data files (the models, the figure scripts): beside an
// installed program first (<prefix>/share/shearer-sim, as `cmake --install` lays them out),
// else in the source tree it was built from.
#pragma once

#include <string>

namespace shearer {

/// The file `relative` (e.g. "models/shearer.urdf", "viz/figures.py") of the installed data
/// folder <prefix>/share/shearer-sim when the running program sits in <prefix>/bin and the
/// file is there; otherwise the same file in the source tree the program was built from.
std::string dataFile(const std::string& relative);

}  // namespace shearer
