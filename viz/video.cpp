#include "video.h"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <future>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "ffmpeg_pipe.h"
#include "renderer.h"

namespace shearer::viz {
namespace {

/// Output times drift by round-off (docs/pitfalls.md #13): a state this close before a frame time
/// counts as at it, s.
constexpr double kTimeTol = 1e-9;
/// Frames captured but not yet drawn; beyond this the run waits for the worker.
constexpr std::size_t kQueueDepth = 4;

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

void VideoOptions::validate() const {
  if (!(fps > 0 && fps <= 240)) throw std::invalid_argument("video: fps must lie in (0, 240]");
  if (width < 16 || height < 16 || width > 8192 || height > 8192 || width % 2 || height % 2)
    throw std::invalid_argument("video: size must be even numbers of pixels in [16, 8192]");
  if (!(slowdown > 0)) throw std::invalid_argument("video: slowdown must be > 0");
  if (!(t_start >= 0)) throw std::invalid_argument("video: start time must be >= 0 s");
  if (!(t_end > t_start)) throw std::invalid_argument("video: end time must exceed the start");
  if (!(snapshot_time >= 0)) throw std::invalid_argument("video: snapshot time must be >= 0 s");
  if (samples < -1 || samples > 16)
    throw std::invalid_argument("video: samples must lie in [0, 16] (-1: automatic)");
  if (!(chart_window > 0)) throw std::invalid_argument("video: chart window must be > 0 s");
}

void clampToRun(VideoOptions& o, double t_run_end) {
  if (!o.snapshot.empty() && o.snapshot_time > t_run_end + kTimeTol)
    throw std::invalid_argument("video: snapshot time lies after the end of the run");
  if (t_run_end < o.t_end) o.t_end = t_run_end;
}

double frameTime(const VideoOptions& o, long k) {
  return o.t_start + static_cast<double>(k) / (o.fps * o.slowdown);
}

long expectedFrameCount(const VideoOptions& o, double t_run_end) {
  const double end = std::min(o.t_end, t_run_end);
  if (end <= o.t_start) return 0;
  // Frames k with t_k < t_end (exclusive) when the video ends before the run; with t_k up
  // to the run's last instant otherwise.
  const double n = (end - o.t_start) * o.fps * o.slowdown;
  if (o.t_end <= t_run_end) return static_cast<long>(std::ceil(n - 1e-6));
  return static_cast<long>(std::floor(n + 1e-6)) + 1;
}

/// One captured frame on its way to the renderer.
struct Job {
  SceneFrame frame;
  Overlay overlay;
  int repeat = 0;         ///< video frames to write with this image
  bool snapshot = false;  ///< also write the PNG
};

/// Renders, draws the overlay and encodes, on its own thread or inline.
class VideoRecorder::Worker {
 public:
  Worker(const TrainScene& scene, const VideoOptions& o, std::string title)
      : scene_(scene), opt_(o), title_(std::move(title)) {
    if (!opt_.threaded) {
      setup();
      return;
    }
    std::promise<void> ready;
    std::future<void> started = ready.get_future();
    thread_ = std::thread([this, &ready]() {
      try {
        setup();
        ready.set_value();
      } catch (...) {
        ready.set_exception(std::current_exception());
        return;
      }
      loop();
    });
    try {
      started.get();
    } catch (...) {
      thread_.join();
      throw;
    }
  }

  ~Worker() {
    if (thread_.joinable()) {
      {
        std::lock_guard<std::mutex> lock(mu_);
        closing_ = true;
      }
      cv_.notify_all();
      thread_.join();
    }
  }

  void submit(Job job) {
    if (!opt_.threaded) {
      process(job);
      return;
    }
    const auto t0 = Clock::now();
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [this] { return queue_.size() < kQueueDepth || error_; });
    stats_.wait_ms += msSince(t0);
    if (error_) std::rethrow_exception(error_);
    queue_.push_back(std::move(job));
    lock.unlock();
    cv_.notify_all();
  }

  /// Drains the queue, stops the thread, closes the video; returns the statistics.
  VideoStats finish() {
    if (thread_.joinable()) {
      {
        std::lock_guard<std::mutex> lock(mu_);
        closing_ = true;
      }
      cv_.notify_all();
      thread_.join();
    }
    if (error_) std::rethrow_exception(error_);
    if (pipe_) pipe_->finish();
    return stats_;
  }

 private:
  void setup() {
    const int samples = opt_.samples >= 0 ? opt_.samples : (opt_.file.empty() ? 4 : 0);
    renderer_ = std::make_unique<Renderer>(opt_.width, opt_.height, samples);
    const bool inset = opt_.overlay && opt_.inset;
    renderer_->setScene(scene_, opt_.parts, inset ? opt_.overview_parts : PartSet(0));
    const OverlayLayout lay = overlayLayout(opt_.width, opt_.height);
    const Viewport full{0, 0, opt_.width, opt_.height};
    std::vector<SweptBound> focus =
        partBounds(scene_, PartSet(opt_.parts.bits() & opt_.focus.bits()));
    if (focus.empty()) focus = partBounds(scene_, opt_.parts);
    renderer_->setCamera(Camera::frame(opt_.view, focus, opt_.overlay ? lay.view : full, opt_.width,
                                       opt_.height, 0.04, partBounds(scene_, opt_.parts)),
                         opt_.overlay ? lay.view : full);
    if (inset)
      renderer_->setInset(Camera::frame(View::Iso, partBounds(scene_, opt_.overview_parts),
                                        lay.inset, opt_.width, opt_.height, 0.06),
                          lay.inset);
    if (opt_.overlay)
      painter_ =
          std::make_unique<OverlayPainter>(opt_.width, opt_.height, title_, opt_.t_start,
                                           opt_.t_end, opt_.chart_window, opt_.slowdown, inset);
    stats_.renderer = renderer_->rendererInfo();
    // One frame before the run, so that compiling the shaders (llvmpipe compiles them on
    // first use, about a second) does not fall on a frame.
    SceneFrame warm;
    warm.X_GB.assign(scene_.items().size(), SimTK::Transform());
    warm.contact_p.assign(scene_.contacts().size(), SimTK::Vec3(0));
    warm.contact_load.assign(scene_.contacts().size(), 0.0);
    renderer_->render(warm, image_);
    if (!opt_.file.empty())
      pipe_ = std::make_unique<FfmpegPipe>(opt_.file, opt_.width, opt_.height, opt_.fps);
  }

  void loop() {
    for (;;) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait(lock, [this] { return !queue_.empty() || closing_; });
        if (queue_.empty()) return;
        job = std::move(queue_.front());
        queue_.pop_front();
      }
      cv_.notify_all();
      try {
        process(job);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu_);
        error_ = std::current_exception();
        queue_.clear();
        cv_.notify_all();
        return;
      }
    }
  }

  void process(const Job& job) {
    auto t0 = Clock::now();
    renderer_->render(job.frame, image_);
    stats_.render_ms += msSince(t0);
    ++stats_.renders;
    if (painter_) {
      t0 = Clock::now();
      painter_->paint(image_, job.overlay);
      stats_.overlay_ms += msSince(t0);
    }
    if (job.snapshot) image_.writePng(opt_.snapshot);
    if (pipe_) {
      t0 = Clock::now();
      for (int i = 0; i < job.repeat; ++i) pipe_->write(image_.data());
      stats_.write_ms += msSince(t0);
      stats_.frames += job.repeat;
    }
  }

  const TrainScene& scene_;
  VideoOptions opt_;
  std::string title_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<OverlayPainter> painter_;
  std::unique_ptr<FfmpegPipe> pipe_;
  Image image_;
  VideoStats stats_;
  std::thread thread_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Job> queue_;
  bool closing_ = false;
  std::exception_ptr error_;
};

VideoRecorder::VideoRecorder(const DriveTrain& train, const VideoOptions& o) : opt_(o) {
  if (!opt_.enabled()) {
    finished_ = true;
    return;
  }
  opt_.validate();
  scene_ = std::make_unique<TrainScene>(train);
  std::string title = opt_.title;
  if (title.empty())
    title = train.getModel().name + (opt_.view == View::Axial ? " · axial view" : " · iso view");
  snapshot_pending_ = !opt_.snapshot.empty();
  worker_ = std::make_unique<Worker>(*scene_, opt_, title);
}

VideoRecorder::~VideoRecorder() {
  if (!finished_) {
    try {
      finish();
    } catch (...) {
      // Reported by finish() when the caller calls it; nothing to do in a destructor.
    }
  }
}

double VideoRecorder::nextFrameTime() const {
  double t = std::numeric_limits<double>::infinity();
  if (finished_ || failure_) return t;
  if (!opt_.file.empty()) {
    const double tk = frameTime(opt_, next_k_);
    if (tk < opt_.t_end - kTimeTol) t = tk;
  }
  if (snapshot_pending_) t = std::min(t, opt_.snapshot_time);
  return t;
}

bool VideoRecorder::due(double t) const {
  return t >= nextFrameTime() - kTimeTol;
}

void VideoRecorder::frame(const SimTK::State& s, const Overlay& o) {
  const double t = s.getTime();
  if (!due(t)) return;
  Job job;
  if (!opt_.file.empty())
    while (true) {
      const double tk = frameTime(opt_, next_k_);
      if (tk > t + kTimeTol || tk >= opt_.t_end - kTimeTol) break;
      ++job.repeat;
      ++next_k_;
    }
  if (snapshot_pending_ && t >= opt_.snapshot_time - kTimeTol) {
    job.snapshot = true;
    snapshot_pending_ = false;
  }
  if (job.repeat == 0 && !job.snapshot) return;
  job.frame = scene_->capture(s);
  job.overlay = o;
  if (std::isnan(job.overlay.t)) job.overlay.t = t;
  try {
    worker_->submit(std::move(job));
  } catch (const std::exception& e) {
    // A failed video must not stop the run: no more frames, and finish() reports it.
    failure_ = std::current_exception();
    std::fprintf(stderr, "%s; the run goes on without video\n", e.what());
  }
}

void VideoRecorder::finish() {
  if (finished_) return;
  finished_ = true;
  if (failure_) {
    worker_.reset();  // closes what ffmpeg got so far
    std::rethrow_exception(failure_);
  }
  stats_ = worker_->finish();
  if (snapshot_pending_)
    throw std::runtime_error("video: the run ended before the snapshot time; no " + opt_.snapshot +
                             " written");
}

}  // namespace shearer::viz
