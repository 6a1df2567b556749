// compare: the README's main job. Runs scheme 1, scheme 2 and (unless --schemes says
// otherwise) the coordinated scheme on one model, prints and writes the side-by-side table:
// adjusting time, steady i_rms before and after, peak i_rms against the allowable current,
// drum load and mesh force before and after, and the stability verdict. Its options and its
// program.
#pragma once

#include <string>

#include "app/run_options.h"

namespace shearer {

/// The options of compare: the scheme options, given to every scheme it runs.
struct CompareOptions {
  static constexpr const char* kName = "compare";  ///< the executable
  /// The first line of --help.
  static constexpr const char* kTitle =
      "compare: the paper's two schemes (and the coordinated one) side by side";
  static constexpr unsigned kGroups = kSchemeGroups;     ///< its groups
  CommonOptions run = runDefaults(kName, 6.0, kGroups);  ///< the run's options
  SchemeFlags scheme;                                    ///< the schemes'
  std::string schemes = "1,2,c";                         ///< --schemes: a comma list of 1, 2, c
};

/// Declares compare's options.
void declare(OptionVisitor& v, CompareOptions& o);
/// Checks compare's options once all are known (checkRunOptions()).
void checkOptions(const CompareOptions& o);

/// The compare executable once its options are parsed: each scheme into its own folder (and
/// video, FILE_scheme1.mp4, ...), compare.md, compare.json, the figures. Returns the exit
/// code.
int compareProgram(const CompareOptions& o);

}  // namespace shearer
