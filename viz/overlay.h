// The overlay drawn on each video frame: the key signals as text, i_rms against its allowable
// value and the drum load as strip charts, the scheme phase, and the mesh-force colour key.
#pragma once

#include <Simbody.h>

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "camera.h"
#include "image.h"
#include "system/drive_train.h"
#include "text.h"

namespace shearer::viz {

/// The values shown on one frame. NaN: not shown (e.g. no current with the ideal drive).
struct Overlay {
  double t = std::numeric_limits<double>::quiet_NaN();  ///< simulated time, s (NaN: the state's)
  double n_motor_rpm = std::numeric_limits<double>::quiet_NaN();  ///< motor speed, r/min
  double n_drum_rpm = std::numeric_limits<double>::quiet_NaN();   ///< drum speed, r/min
  double M_d_kNm = std::numeric_limits<double>::quiet_NaN();      ///< drum load, kN m
  double i_rms_A = std::numeric_limits<double>::quiet_NaN();      ///< filtered RMS current, A
  double i_allow_A = std::numeric_limits<double>::quiet_NaN();    ///< allowable RMS current, A
  std::string phase;  ///< scheme phase, e.g. "speed ramp 1350 -> 1485 r/min"
};

/// The overlay values of a train's state (realized to Velocity at least): speeds, drum load,
/// i_rms; `i_allow_A` the allowable current (NaN: the motor's rated current).
Overlay makeOverlay(const DriveTrain& train, const SimTK::State& s, const std::string& phase = "",
                    double i_allow_A = std::numeric_limits<double>::quiet_NaN());

/// Where things go on a frame with the overlay, pixels: the main 3D view at the top left,
/// a column on the right with the signals, the title and colour key, and an overview of the
/// whole train; the strip charts along the bottom.
struct OverlayLayout {
  Viewport view;     ///< main 3D view (the camera frames its parts in here)
  Viewport signals;  ///< signals panel
  Viewport key;      ///< title and mesh-force colour key
  Viewport inset;    ///< overview of the whole train
  Viewport charts;   ///< strip charts
};

/// The layout of a width x height frame.
OverlayLayout overlayLayout(int width, int height);

/// Draws overlays and keeps the strip charts' history (one sample per drawn frame).
class OverlayPainter {
 public:
  /// `title` is shown at the top right (model name, view); the charts span [t0, t1] of
  /// simulated time (s), or a window of `window` s that scrolls when t1 is infinite;
  /// `slowdown` is shown next to the time; `inset`: frame the overview inset.
  OverlayPainter(int width, int height, std::string title, double t0, double t1, double window,
                 double slowdown, bool inset = true);
  ~OverlayPainter();

  /// Adds `o` to the history and draws the overlay on `img` (its size as constructed).
  void paint(Image& img, const Overlay& o);

 private:
  struct Chart;
  void drawChart(Image& img, const Chart& c, int x0, int y0, int x1, int y1, double t_now);

  int w_, h_;
  OverlayLayout lay_;
  std::string title_;
  double t0_, t1_, window_, slowdown_;
  bool inset_;
  std::unique_ptr<TextRenderer> big_, text_, small_, mono_;
  std::vector<double> t_, i_rms_, M_d_;
  double i_allow_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace shearer::viz
