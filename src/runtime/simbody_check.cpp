#include "runtime/simbody_check.h"

#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>

#ifndef SHEARER_SIMBODY_EXPECT_LABEL
#error "SHEARER_SIMBODY_EXPECT_LABEL must come from the configure step (cmake/SimbodyNdebug.cmake)"
#endif

extern "C" void SimTK_about_SimTKcommon(const char* key, int maxlen, char* value);

namespace shearer {
namespace {

/// A function Simbody defines only without NDEBUG (CacheEntryInfo::recordPrerequisiteVersions),
/// by its mangled name: present in the dynamic symbol table of a debug build, absent in Release.
constexpr const char* kDebugOnlySymbol =
    "_ZN5SimTK14CacheEntryInfo26recordPrerequisiteVersionsERKNS_9StateImplE";

}  // namespace

std::string SimbodyLibraryCheck::message() const {
  if (matches()) return "";
  auto describe = [](const std::string& label, bool debug) {
    return "build label '" + label + "', debug-only code " + (debug ? "present" : "absent");
  };
  return "the Simbody library loaded, " + loaded_path + " (" +
         describe(loaded_label, loaded_debug_symbols) +
         "), is not the one this program was built for, " + expected_path + " (" +
         describe(expected_label, expected_debug_symbols) +
         "). Simbody's State layout differs between the two and every run would crash. The "
         "dynamic loader skips a run path it cannot read (another user's home folder) and "
         "takes the system's library instead: run as the user who built it, point "
         "LD_LIBRARY_PATH at the expected library's folder, or build Simbody into a prefix "
         "every user can read (SHEARER_SIMBODY_PREFIX, README.md \"Several users\")";
}

SimbodyLibraryCheck checkSimbodyLibrary() {
  SimbodyLibraryCheck c;
  c.expected_path = SHEARER_SIMBODY_EXPECT_LIB;
  c.expected_label = SHEARER_SIMBODY_EXPECT_LABEL;
  c.expected_debug_symbols = c.expected_label == "debug";
  char value[64] = {0};
  SimTK_about_SimTKcommon("debug", sizeof value, value);
  const std::string label = value;
  c.loaded_label = label.find("release") != std::string::npos ? "release"
                   : label.find("debug") != std::string::npos ? "debug"
                                                              : label;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&SimTK_about_SimTKcommon), &info) != 0 && info.dli_fname)
    c.loaded_path = info.dli_fname;
  else
    c.loaded_path = "(unknown file)";
  c.loaded_debug_symbols = dlsym(RTLD_DEFAULT, kDebugOnlySymbol) != nullptr;
  return c;
}

void requireMatchingSimbody(const char* program) {
  const SimbodyLibraryCheck c = checkSimbodyLibrary();
  if (c.matches()) return;
  std::fprintf(stderr, "%s: %s\n", program, c.message().c_str());
  std::fflush(stderr);
  std::_Exit(2);
}

}  // namespace shearer
