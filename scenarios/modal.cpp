// modal: natural frequencies and mode shapes per meshing condition, the Campbell diagram and
// modes.json (src/app/modal_app.h).
#include "app/modal_app.h"

int main(int argc, char** argv) {
  using namespace shearer;
  ModalAppOptions o;
  return optionsMain(argc, argv, o, nullptr, [&] { return modalProgram(o); });
}
