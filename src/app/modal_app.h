// modal: natural frequencies and mode shapes of the drive train per meshing condition (the
// paper's Table 2), the Campbell diagram of the planetary mesh-frequency orders against them,
// and modes.json (docs/theory.md section 7): its options and its program.
#pragma once

#include <string>
#include <vector>

#include "app/option.h"
#include "runtime/data_path.h"

namespace shearer {

/// The options of modal.
struct ModalAppOptions {
  static constexpr const char* kName = "modal";  ///< the executable
  /// The first line of --help.
  static constexpr const char* kTitle =
      "modal: natural frequencies per meshing condition and the Campbell diagram";
  std::string model_path = dataFile("models/shearer.urdf");  ///< --model
  std::string out = "results/modal";                         ///< --out
  /// --drum-speed: the operating drum speed of the Campbell diagram, r/min (0: the model's).
  double drum_speed_rpm = 0;
  std::string mesh_form = "generalized";  ///< --mesh-form: of the finite-difference stiffness
  bool figures = true;                    ///< --no-figures turns campbell.png off
  std::string stiffness = "analytic";     ///< --stiffness analytic|fd
  std::string orders = "auto";            ///< --orders K1:K2 or auto
  std::string speed_range =
      "0.5:1.5";               ///< --speed-range LOW:HIGH, fractions of the operating speed
  std::vector<double> phases;  ///< --phase: mesh-cycle positions, teeth passed in [0, 1)
};

/// Declares modal's options.
void declare(OptionVisitor& v, ModalAppOptions& o);
/// Checks modal's options once all are known (--out not a file).
void checkOptions(const ModalAppOptions& o);

/// The modal executable once its options are parsed: the analysis, the printed tables,
/// modes.json, table.txt and (unless --no-figures) campbell.png. Returns the exit code.
int modalProgram(const ModalAppOptions& o);

}  // namespace shearer
