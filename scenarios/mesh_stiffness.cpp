// mesh_stiffness: the time-varying mesh stiffness of every mesh from its tooth geometry
// (src/app/mesh_stiffness_app.h).
#include "app/mesh_stiffness_app.h"

int main(int argc, char** argv) {
  using namespace shearer;
  MeshStiffnessOptions o;
  return optionsMain(argc, argv, o, nullptr, [&] { return meshStiffnessProgram(o); });
}
