// The start-up check of the Simbody library a process actually loaded. Simbody's State layout
// depends on NDEBUG, so a program compiled against one build of Simbody and run against
// another (a run path the dynamic loader skipped, an LD_LIBRARY_PATH, a library replaced
// after the build) crashes at its first realize. The configure step reads the library's build
// label and its debug-only symbols (cmake/SimbodyNdebug.cmake); this check reads the same two
// marks from the library in memory and refuses a mismatch with a message, not a crash.
#pragma once

#include <string>

namespace shearer {

/// What the build expected and what the process loaded.
struct SimbodyLibraryCheck {
  std::string loaded_path;              ///< file of the SimTKcommon the process loaded
  std::string expected_path;            ///< file the build was configured against
  std::string loaded_label;             ///< "debug" or "release", as the loaded library reports it
  std::string expected_label;           ///< the label the build was compiled for
  bool loaded_debug_symbols = false;    ///< the loaded library has Simbody's debug-only code
  bool expected_debug_symbols = false;  ///< the build was compiled for such a library
  /// Whether the loaded library is built as the program expects (both marks agree).
  bool matches() const {
    return loaded_label == expected_label && loaded_debug_symbols == expected_debug_symbols;
  }
  /// The refusal message for a mismatch: both paths, both labels, what to do; "" on a match.
  std::string message() const;
};

/// Reads both marks of the SimTKcommon library loaded into this process.
SimbodyLibraryCheck checkSimbodyLibrary();

/// checkSimbodyLibrary(), and on a mismatch prints its message to stderr, prefixed with
/// `program`, and ends the process with exit code 2 (bad input: nothing was simulated).
void requireMatchingSimbody(const char* program);

}  // namespace shearer
