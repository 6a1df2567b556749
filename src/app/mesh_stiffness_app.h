// mesh_stiffness: the time-varying mesh stiffness of every mesh of a model from its tooth
// geometry (docs/tvms.md): DIR/tvms.csv (mesh, xi, k), DIR/tvms.png, and per mesh the
// minimum, maximum and mean with the single- and double-contact zones beside the model's
// rectangular k_single and k_double. Its options and its program.
#pragma once

#include <string>

#include "app/option.h"
#include "runtime/data_path.h"

namespace shearer {

/// The options of mesh_stiffness.
struct MeshStiffnessOptions {
  static constexpr const char* kName = "mesh_stiffness";  ///< the executable
  /// The first line of --help.
  static constexpr const char* kTitle =
      "mesh_stiffness: the mesh stiffness of every mesh from its tooth geometry";
  std::string model_path = dataFile("models/shearer.urdf");  ///< --model
  std::string out = "results/mesh_stiffness";                ///< --out
  int samples = 1000;                                        ///< --samples per mesh cycle
  bool figures = true;                                       ///< --no-figures: no tvms.png
};

/// Declares mesh_stiffness's options.
void declare(OptionVisitor& v, MeshStiffnessOptions& o);
/// Checks mesh_stiffness's options once all are known (nothing to check).
void checkOptions(const MeshStiffnessOptions& o);

/// The mesh_stiffness executable once its options are parsed: tvms.csv, the printed zones,
/// tvms.png. Returns the exit code.
int meshStiffnessProgram(const MeshStiffnessOptions& o);

}  // namespace shearer
