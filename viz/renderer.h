// Headless OpenGL rendering of a TrainScene through OSMesa (Mesa's software rasteriser,
// llvmpipe): no display, no GPU. Lit, multisampled, with mesh force shown as colour on the
// teeth around each loaded pitch point.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "camera.h"
#include "image.h"
#include "train_scene.h"

namespace shearer::viz {

class Renderer {
 public:
  /// An off-screen GL context of width x height pixels; `samples` multisampling samples per
  /// pixel (0 or 1: none; capped by the implementation). Throws std::runtime_error when no
  /// context can be made.
  Renderer(int width, int height, int samples = 4);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Uploads the geometry of the parts drawn in the main view and in the overview inset (once
  /// per scene).
  void setScene(const TrainScene& scene, PartSet parts, PartSet overview_parts = PartSet());
  /// Camera to draw with, and the part of the image it draws into (empty: the whole image;
  /// the rest is left a plain colour for the overlay's panels).
  void setCamera(const Camera& camera, const Viewport& rect = {});
  const Camera& camera() const { return camera_; }
  /// Also draws the scene with `camera` inside `rect` (an overview inset), on a plain
  /// background.
  void setInset(const Camera& camera, const Viewport& rect);

  /// Draws one frame (body poses and mesh loads from `frame`) into `out` (resized).
  void render(const SceneFrame& frame, Image& out);

  int width() const { return w_; }
  int height() const { return h_; }
  /// Multisampling samples actually used.
  int samples() const { return samples_; }
  /// GL_RENDERER and GL_VERSION strings of the context.
  std::string rendererInfo() const;

 private:
  struct Gl;
  void makeCurrent();
  /// Compiles the shaded program for `contacts` spots, once.
  void compileProgram(int contacts);
  void drawItems(const SceneFrame& frame, const Camera& camera, bool overview);
  void releaseMeshes();
  void updateVisibility();

  int w_, h_, samples_ = 0;
  std::unique_ptr<Gl> gl_;
  Camera camera_;
  Viewport view_rect_;
  bool inset_ = false;
  Camera inset_camera_;
  Viewport inset_rect_;
};

/// Bounds of the selected parts of a scene, for Camera::frame.
std::vector<SweptBound> partBounds(const TrainScene& scene, PartSet parts);

}  // namespace shearer::viz
