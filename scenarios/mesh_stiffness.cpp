// mesh_stiffness: the time-varying mesh stiffness of every mesh from its tooth geometry
// (src/app/mesh_stiffness_app.h).
#include "app/mains.h"

int main(int argc, char** argv) {
  return shearer::meshStiffnessMain(argc, argv);
}
