// An orthographic camera that frames the swept bounds of the shown parts, fixed for a whole
// video so that nothing jitters as the bodies turn.
#pragma once

#include <Simbody.h>

#include <array>
#include <vector>

#include "train_scene.h"

namespace shearer::viz {

/// Axial: along the axes from the input side (+z towards the viewer). Iso: from the front,
/// above and to the right, so the drum's vanes and the gears' faces both show.
enum class View { Axial, Iso };

/// A rectangle of the image in pixels, origin at the top-left corner, y down.
struct Viewport {
  int x = 0, y = 0, w = 0, h = 0;
};

/// Maps the housing frame onto the whole image; the framed bounds fill the chosen viewport
/// (parts may reach outside it, onto the rest of the image, without being cut off).
class Camera {
 public:
  /// Frames `bounds` in viewport `vp` of an image of image_w x image_h pixels, with a
  /// relative margin on each side; the depth range also takes in `also_visible` (parts drawn
  /// but not framed).
  static Camera frame(View view, const std::vector<SweptBound>& bounds, const Viewport& vp,
                      int image_w, int image_h, double margin = 0.04,
                      const std::vector<SweptBound>& also_visible = {});

  /// World (housing frame) to clip coordinates over the whole image, column-major 4x4 for GL.
  std::array<float, 16> viewProjection() const;
  /// Unit vector from the scene towards the viewer, housing frame.
  SimTK::Vec3 towardsViewer() const { return back_; }
  SimTK::Vec3 right() const { return right_; }
  SimTK::Vec3 up() const { return up_; }
  /// Pixel position of a point (housing frame, m): x right, y down from the image's top row.
  SimTK::Vec2 project(const SimTK::Vec3& p_G) const;
  /// Pixels per metre in the image plane.
  double scale() const { return s_; }

 private:
  SimTK::Vec3 right_, up_, back_;  ///< camera axes in the housing frame
  SimTK::Vec3 centre_;             ///< centre of the framed volume, m
  double s_ = 1;                   ///< pixels per metre
  double cx_ = 0, cy_ = 0;         ///< pixel position of the centre
  double hz_ = 1;                  ///< half depth of the view volume, m
  int w_ = 1, h_ = 1;              ///< image size, pixels
};

}  // namespace shearer::viz
