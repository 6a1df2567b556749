// Linked into every executable as an object of its own (CMake target shearer_startup_check),
// so that no main can forget it: before main() runs, the process refuses a Simbody library
// built otherwise than the one it was compiled for (runtime/simbody_check.h), with exit code 2
// and both library paths, instead of crashing at the first realize.
#include <cstdio>
#include <cstring>
#include <string>

#include "runtime/simbody_check.h"

namespace {

/// The process's command name as the kernel has it (/proc/self/comm): argv is not reachable
/// before main().
std::string programName() {
  char name[64] = {0};
  if (std::FILE* f = std::fopen("/proc/self/comm", "r")) {
    if (std::fgets(name, sizeof name, f)) name[std::strcspn(name, "\n")] = '\0';
    std::fclose(f);
  }
  return name[0] ? name : "shearer";
}

struct StartupCheck {
  StartupCheck() { shearer::requireMatchingSimbody(programName().c_str()); }
};
const StartupCheck kStartupCheck;

}  // namespace
