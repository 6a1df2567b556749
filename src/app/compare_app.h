// compare: the README's main job. Runs scheme 1, scheme 2 and (unless --schemes says
// otherwise) the coordinated scheme on one model, prints and writes the side-by-side table:
// adjusting time, steady i_rms before and after, peak i_rms against the allowable current,
// drum load and mesh force before and after, and the stability verdict. Its options and its
// program.
#pragma once

#include <string>

#include "app/run_options.h"

namespace shearer {

/// compare: the schemes side by side.
inline constexpr RunScenario kCompare{
    "compare", "compare: the paper's two schemes (and the coordinated one) side by side", 6.0,
    kSchemeGroups};

/// The options of compare: the scheme options, given to every scheme it runs.
struct CompareOptions : SchemeOptions<kCompare> {
  std::string schemes = "1,2,c";  ///< --schemes: a comma list of 1, 2, c
};

/// Declares compare's options: the scheme's, then --schemes.
void declare(OptionVisitor& v, CompareOptions& o);

/// The compare executable once its options are parsed: each scheme into its own folder (and
/// video, FILE_scheme1.mp4, ...), compare.md, compare.json, the figures. Returns the exit
/// code.
int compareProgram(const CompareOptions& o);

}  // namespace shearer
