#include "video/video_extension.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>

#include "app/run_options.h"
#include "sim/format.h"
#ifdef SHEARER_HAVE_VIZ
#include "viz/video_flags.h"
#endif

namespace shearer {

#ifdef SHEARER_HAVE_VIZ
namespace {

/// Video and snapshot: frames are taken from the output rows' states when due. A failed
/// video costs the video only: the CSV and the summary are still written, summary.json's
/// "video" says why, and the executable's exit code is kExitInternal (noteOutputFailure()).
class VideoObserver : public RunObserver {
 public:
  VideoObserver(const ScenarioRun& run, const viz::VideoOptions& video, double duration)
      : run_(run), video_options_(video) {
    viz::VideoOptions vo = video;
    viz::clampToRun(vo, duration);
    if (vo.title.empty()) vo.title = run.model.name;
    video_ = std::make_unique<viz::VideoRecorder>(*run.train, vo);
  }
  void row(const SimTK::State& s) override {
    if (!error_.empty() || !video_->due(s.getTime())) return;
    try {
      video_->frame(
          s, viz::makeOverlay(*run_.train, s, run_.phase_at ? run_.phase_at(s.getTime()) : "",
                              run_.allowable_A));
    } catch (const std::exception& e) {
      // The run goes on without frames; finish() reports the failure.
      error_ = oneLine(e.what());
    }
  }
  nlohmann::json finish() override {
    const viz::VideoOptions& o = video_options_;
    try {
      if (!error_.empty()) throw std::runtime_error(error_);
      video_->finish();
      const viz::VideoStats& vs = video_->stats();
      const double renders = std::max<long>(1, vs.renders);
      const nlohmann::json j = {{"file", o.file},
                                {"snapshot", o.snapshot},
                                {"frames", vs.frames},
                                {"renders", vs.renders},
                                {"size", std::to_string(o.width) + "x" + std::to_string(o.height)},
                                {"fps", o.fps},
                                {"slowdown", o.slowdown},
                                {"render_ms_per_frame", vs.render_ms / renders},
                                {"overlay_ms_per_frame", vs.overlay_ms / renders},
                                {"write_ms_per_frame", vs.write_ms / renders},
                                {"run_wait_ms", vs.wait_ms},
                                {"renderer", vs.renderer}};
      if (!o.file.empty())
        std::cout << "video: " << o.file << " (" << vs.frames << " frames, "
                  << shortNumber(vs.render_ms / renders) << " ms render per frame)\n";
      if (!o.snapshot.empty()) std::cout << "snapshot: " << o.snapshot << "\n";
      return j;
    } catch (const std::exception& e) {
      const std::string what = oneLine(e.what());
      noteOutputFailure(
          (o.file.empty() ? "the snapshot " + o.snapshot
                          : "the video " + o.file +
                                (o.snapshot.empty() ? std::string()
                                                    : " (and the snapshot " + o.snapshot + ")")) +
          " was not made: " + what);
      return {{"file", o.file}, {"snapshot", o.snapshot}, {"error", what}};
    }
  }
  std::string key() const override { return "video"; }

 private:
  const ScenarioRun& run_;
  const viz::VideoOptions video_options_;
  std::unique_ptr<viz::VideoRecorder> video_;
  std::string error_;  ///< why a frame failed, "" while all is well
};

/// `path` with "_<tag>" before its extension (FILE.mp4 -> FILE_scheme1.mp4); as it is for
/// an empty path or tag.
std::string tagged(const std::string& path, const std::string& tag) {
  if (path.empty() || tag.empty()) return path;
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return path + "_" + tag;
  return path.substr(0, dot) + "_" + tag + path.substr(dot);
}

/// --video, --snapshot and their settings (viz/video_flags.h) and the observer they ask for.
class VideoExtension : public RunExtension {
 public:
  void addFlags(CLI::App& app) override { viz::addVideoFlags(app, video_); }
  void check() const override {
    // A video or snapshot whose folder does not exist could not be written: refuse it
    // before anything is simulated.
    std::error_code ec;
    for (const auto& [flag, path] :
         {std::pair<const char*, const std::string*>{"--video", &video_.file},
          {"--snapshot", &video_.snapshot}}) {
      if (path->empty()) continue;
      const std::filesystem::path dir = std::filesystem::path(*path).parent_path();
      if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
        throw CLI::ValidationError(
            flag, "'" + *path + "': the folder '" + dir.string() + "' does not exist");
    }
  }
  std::vector<RunObserverFactory> observers(const CommonOptions& o,
                                            const std::string& tag) const override {
    if (!video_.enabled()) return {};
    // One video (and snapshot) per run of a tag: FILE.mp4 becomes FILE_<tag>.mp4.
    viz::VideoOptions v = video_;
    v.file = tagged(video_.file, tag);
    v.snapshot = tagged(video_.snapshot, tag);
    const double duration = o.duration;
    return {[v, duration](const ScenarioRun& run) -> std::unique_ptr<RunObserver> {
      return std::make_unique<VideoObserver>(run, v, duration);
    }};
  }

 private:
  viz::VideoOptions video_;
};

}  // namespace
#endif

std::unique_ptr<RunExtension> makeVideoExtension() {
#ifdef SHEARER_HAVE_VIZ
  return std::make_unique<VideoExtension>();
#else
  return nullptr;
#endif
}

}  // namespace shearer
