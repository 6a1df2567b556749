// fault_study: the same scheme run twice on the same model, healthy and with a tooth fault,
// and the fault's orders and current sidebands compared (docs/diagnostics.md, "Tooth
// faults"): its options and its program. The fault is the model file's (<shearer:fault>) or,
// when the file declares none, the one of the --fault-* options; both runs then use the
// tooth-geometry stiffness on both planetary meshes, so that they differ by the fault alone.
#pragma once

#include <string>
#include <vector>

#include "app/run_options.h"

namespace shearer {

/// The --fault-* options: the fault built into the model when its file declares none.
struct FaultFlags {
  std::string gear = "planet";      ///< --fault-gear sun|planet|ring
  int planet = 1;                   ///< --fault-planet: 1..N
  int tooth = 0;                    ///< --fault-tooth: 0..z-1
  std::string type = "root_crack";  ///< --fault-type root_crack|spall|missing
  double depth_pct = 30;            ///< --crack-depth, % of the depth to the centre line
  double angle_deg = 45;            ///< --crack-angle, deg
  double spall_width_mm = 10;       ///< --spall-width, mm
  double spall_length_mm = 3;       ///< --spall-length, mm
};

/// fault_study: order tracking always on, at the drum by default. 20 s: about 10 drum
/// revolutions at the default model's 30 r/min, so the order spectrum resolves 0.1 order
/// and the current window after the change (from 2.5 s) 0.06 Hz.
inline constexpr RunScenario kFaultStudy{
    "fault_study",
    "fault_study: a scheme run healthy and with a tooth fault, the fault's orders and current "
    "sidebands compared",
    20.0, kGroupFigures | kGroupSchedule | kGroupHaulLow | kGroupOrdersAlways};

/// The options of fault_study. Not offered (notOffered()): --drive (the study compares the
/// stator current's sidebands, so it runs the drive the model declares), the video (it
/// attaches none), --current-signature (always computed) and --stft-window (no map).
struct FaultStudyOptions : SchemeOptions<kFaultStudy> {
  FaultStudyOptions();  ///< the scheme's defaults but order tracking at the drum
  FaultFlags fault;     ///< the --fault-* options
  int which = 1;        ///< --scheme 1|2
};

/// Declares fault_study's options.
void declare(OptionVisitor& v, FaultStudyOptions& o);
/// The flags fault_study refuses with the reason: --drive, --current-signature, --stft-window.
std::vector<NotOffered> notOffered(const FaultStudyOptions& o);

/// The fault_study executable once its options are parsed: both runs, comparison.csv,
/// summary.json with the verdict per signature, the figures. Returns the exit code.
int faultStudyProgram(const FaultStudyOptions& o);

}  // namespace shearer
