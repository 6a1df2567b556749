// render_demo: loads a model, runs it in steady rolling and records a video and/or a
// snapshot. Shows how a scenario attaches the VideoRecorder to its run.
#include <chrono>
#include <cmath>
#include <iostream>

#include "model/model_io.h"
#include "runtime/data_path.h"
#include "sim/simulation.h"
#include "system/drive_train.h"
#include "viz/video.h"
#include "viz/video_flags.h"

namespace {

struct Timed {
  shearer::RunResult result;
  shearer::viz::VideoStats stats;
  double setup_s = 0;   ///< building the scene, starting the renderer and ffmpeg, s
  double finish_s = 0;  ///< drawing the frames still queued and closing the video, s
};

/// One run from steady rolling to `duration`; with video when `video` is enabled.
Timed runOnce(const shearer::Model& model, const shearer::BuildOptions& bo, double duration,
              const shearer::IntegratorSettings& integ, const shearer::viz::VideoOptions& video,
              bool progress) {
  using namespace shearer;
  DriveTrain train(model, bo);
  SimTK::State s = train.makeState();
  train.setSteadyRolling(s, model.op.w_m);
  const auto t0 = std::chrono::steady_clock::now();
  viz::VideoRecorder recorder(train, video);
  const double setup_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string phase =
      train.getDriveType() == DriveType::Ideal ? "steady rolling, ideal drive" : "steady rolling";
  RunHooks hooks;
  hooks.progress = progress;
  // Output at a whole fraction of the frame period, no longer than 0.1 ms: the reporter's
  // events then land on the frame times, and a snapshot within 0.1 ms of its time.
  const double frame_period = video.framePeriod();
  hooks.output_period = frame_period / std::ceil(frame_period / 1e-4);
  hooks.output = [&](const SimTK::State& st) {
    if (recorder.due(st.getTime())) recorder.frame(st, viz::makeOverlay(train, st, phase));
  };
  Timed out;
  out.setup_s = setup_s;
  out.result = simulate(train.updSystem(), train.updMonitor(), s, duration, integ, hooks);
  const auto t1 = std::chrono::steady_clock::now();
  recorder.finish();
  out.finish_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  out.stats = recorder.stats();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace shearer;
  CLI::App app{"render_demo: a steady-rolling run of a model, recorded as video or snapshot"};
  std::string model_path = dataFile("models/shearer.urdf");
  double duration = 0.5;
  double step = 1e-5;
  std::string drive = "ideal";
  bool timing = false;
  app.add_option("--model", model_path, "model file")->capture_default_str();
  app.add_option("--duration", duration, "simulated time, s")
      ->check(CLI::Range(1e-3, 600.0))
      ->capture_default_str();
  app.add_option("--step", step, "fixed integrator step, s")
      ->check(CLI::Range(1e-7, 1e-3))
      ->capture_default_str();
  app.add_option("--drive", drive, "ideal (speed source) or model (the drive the file declares)")
      ->check(CLI::IsMember({"ideal", "model"}))
      ->capture_default_str();
  app.add_flag("--timing", timing, "run once without video first and report the cost of the video");
  viz::VideoOptions video;
  viz::addVideoFlags(app, video);
  CLI11_PARSE(app, argc, argv);
  try {
    if (!video.enabled())
      throw std::invalid_argument("nothing to record: give --video and/or --snapshot");
    installStopSignalHandlers();
    std::vector<std::string> warnings;
    const Model model = loadModel(model_path, &warnings);
    for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
    BuildOptions bo;
    bo.use_model_drive = drive == "model";
    IntegratorSettings integ;
    integ.step = step;
    viz::clampToRun(video, duration);

    double wall_off = 0;
    if (timing) {
      viz::VideoOptions none;
      wall_off = runOnce(model, bo, duration, integ, none, false).result.wall_s;
    }
    const Timed on = runOnce(model, bo, duration, integ, video, !timing);
    const viz::VideoStats& st = on.stats;
    std::cout << "render_demo on " << model.name << ": " << on.result.ended_by << ", "
              << on.result.t_end << " s simulated in " << on.result.wall_s << " s\n";
    std::cout << "  renderer: " << st.renderer << "\n";
    if (st.renders > 0)
      std::cout << "  " << st.renders << " images rendered, " << st.frames << " video frames ("
                << video.width << "x" << video.height << "): render " << st.render_ms / st.renders
                << " ms, overlay " << st.overlay_ms / st.renders << " ms, pipe "
                << (st.frames ? st.write_ms / st.frames : 0.0) << " ms per frame; the run waited "
                << st.wait_ms << " ms for the renderer\n";
    if (timing) {
      const double wall_on = on.result.wall_s + on.finish_s;
      std::cout << "  wall time of the run without video " << wall_off << " s, with video "
                << wall_on << " s (run " << on.result.wall_s << " s, then " << on.finish_s
                << " s to finish the video): ratio " << wall_on / wall_off << "; setting the "
                << "video up took " << on.setup_s << " s more\n";
    }
    if (!video.file.empty()) std::cout << "  video: " << video.file << "\n";
    if (!video.snapshot.empty()) std::cout << "  snapshot: " << video.snapshot << "\n";
    return on.result.completed ? 0 : 3;
  } catch (const std::exception& e) {
    std::cerr << "render_demo: " << e.what() << "\n";
    return 2;
  }
}
