// Prints how the linked SimTKcommon was built: "debug" (no NDEBUG) or "release" (NDEBUG).
// Run at configure time by cmake/SimbodyNdebug.cmake; it touches no State, so it runs
// whatever the pairing.
#include <cstdio>

extern "C" void SimTK_about_SimTKcommon(const char* key, int maxlen, char* value);

int main() {
  char value[64] = {0};
  SimTK_about_SimTKcommon("debug", sizeof value, value);
  std::printf("%s\n", value);
  return 0;
}
