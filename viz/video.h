// Video and still-image export of a run: a frame reporter that renders the drive train
// headless (OSMesa) at a fixed video frame rate in simulated time, draws the overlay and
// pipes the frames to ffmpeg (H.264 MP4), and writes a PNG snapshot at a chosen time.
//
// Frame k shows the state at simulated time t_k = t_start + k / (fps * slowdown) s, for every
// t_k in [t_start, t_end): a run of T simulated seconds gives T * slowdown seconds of video,
// T * slowdown * fps frames. Call frame() from the run's output callback; it does nothing
// until a frame is due (nextFrameTime()), and repeats the image when the output period is
// longer than the frame period.
#pragma once

#include <Simbody.h>

#include <exception>
#include <limits>
#include <memory>
#include <string>

#include "camera.h"
#include "overlay.h"
#include "system/drive_train.h"
#include "train_scene.h"

namespace shearer::viz {

/// What to record and how.
struct VideoOptions {
  std::string file;      ///< MP4 to write ("" = no video)
  double fps = 30;       ///< video frames per second of video, > 0
  int width = 1280;      ///< frame width, pixels (even)
  int height = 720;      ///< frame height, pixels (even)
  double slowdown = 10;  ///< video seconds per simulated second, > 0 (10: ten times slower)
  double t_start = 0;    ///< first simulated time shown, s
  /// End of the video (exclusive), s; infinite: as long as the run goes. clampToRun() sets it
  /// to the run's end so that the charts span the run.
  double t_end = std::numeric_limits<double>::infinity();
  View view = View::Axial;  ///< main camera
  /// What the main view draws (default: all but the drum, whose large faces cost the most
  /// to fill; it turns in the overview).
  PartSet parts = PartSet::parse("gearbox");
  /// What the main camera frames, among the drawn parts (default: the gears, close up).
  PartSet focus = PartSet::parse("gears");
  bool inset = true;         ///< with the overlay: an overview of the whole train at the right
  PartSet overview_parts;    ///< what the overview draws (default: everything)
  std::string snapshot;      ///< PNG to write ("" = none)
  double snapshot_time = 0;  ///< simulated time of the snapshot, s
  /// Multisampling samples per pixel; -1: automatic, 4 for a snapshot alone and none for a
  /// video (on llvmpipe each sample costs about as much as the whole frame).
  int samples = -1;
  bool overlay = true;        ///< draw the signals overlay
  bool threaded = true;       ///< render and encode on a worker thread, beside the simulation
  std::string title;          ///< top-right title ("" = the model's name)
  double chart_window = 2.0;  ///< strip-chart span when t_end is infinite, s

  /// True when a video or a snapshot is asked for.
  bool enabled() const { return !file.empty() || !snapshot.empty(); }
  /// Simulated time between video frames, s.
  double framePeriod() const { return 1.0 / (fps * slowdown); }
  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// Ends the video at the run's end time (s) if it would run longer.
void clampToRun(VideoOptions& o, double t_run_end);
/// Simulated time of video frame k, s.
double frameTime(const VideoOptions& o, long k);
/// Number of video frames of a run that reaches t_run_end (s).
long expectedFrameCount(const VideoOptions& o, double t_run_end);

/// Cost of what was recorded, for reports.
struct VideoStats {
  long frames = 0;        ///< video frames written (repeats included)
  long renders = 0;       ///< images rendered
  double render_ms = 0;   ///< total GL rendering and read-back, ms
  double overlay_ms = 0;  ///< total overlay drawing, ms
  double write_ms = 0;    ///< total time handing frames to ffmpeg, ms
  double wait_ms = 0;     ///< total time the run waited for the worker, ms
  std::string renderer;   ///< GL renderer and version
};

/// The frame reporter of one run.
class VideoRecorder {
 public:
  /// Builds the scene from the train, starts ffmpeg (if a video is asked for) and the
  /// renderer. Throws std::invalid_argument on bad options, std::runtime_error when ffmpeg or
  /// the GL context cannot start. Does nothing at all when !o.enabled().
  VideoRecorder(const DriveTrain& train, const VideoOptions& o);
  /// Finishes if finish() was not called (errors are then lost).
  ~VideoRecorder();
  VideoRecorder(const VideoRecorder&) = delete;
  VideoRecorder& operator=(const VideoRecorder&) = delete;

  /// Simulated time at which the next frame (video or snapshot) is due, s; infinity when
  /// nothing more is due.
  double nextFrameTime() const;
  /// True when a frame is due at simulated time t (s).
  bool due(double t) const;
  /// Records the state if a frame is due at its time (else returns at once). `s` must be
  /// realized to Velocity at least (the output callback's state is). The overlay's time is
  /// taken from `s` when o.t is NaN. If the video fails (ffmpeg gone, disk full) it says so
  /// on stderr once and records nothing more; the run goes on and finish() throws.
  void frame(const SimTK::State& s, const Overlay& o);
  /// Waits for the frames in flight, closes the video and checks ffmpeg. Throws
  /// std::runtime_error if anything failed on the way.
  void finish();

  const VideoOptions& options() const { return opt_; }
  const TrainScene& scene() const { return *scene_; }
  /// Valid after finish().
  const VideoStats& stats() const { return stats_; }

 private:
  class Worker;
  VideoOptions opt_;
  std::unique_ptr<TrainScene> scene_;
  std::unique_ptr<Worker> worker_;
  long next_k_ = 0;
  bool snapshot_pending_ = false;
  bool finished_ = false;
  std::exception_ptr failure_;
  VideoStats stats_;
};

}  // namespace shearer::viz
