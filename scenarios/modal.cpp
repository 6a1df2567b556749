// modal: natural frequencies and mode shapes per meshing condition, the Campbell diagram and
// modes.json (src/app/modal_app.h).
#include "app/mains.h"

int main(int argc, char** argv) {
  return shearer::modalMain(argc, argv);
}
