#include "scenario_common.h"

#include <algorithm>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "forces/constants.h"
#include "sim/format.h"
#include "sim/output_folder.h"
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
  VideoObserver(const ScenarioRun& run, const CommonOptions& o) : run_(run), o_(o) {
    viz::VideoOptions vo = o.video;
    viz::clampToRun(vo, o.duration);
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
    try {
      if (!error_.empty()) throw std::runtime_error(error_);
      video_->finish();
      const viz::VideoStats& vs = video_->stats();
      const double renders = std::max<long>(1, vs.renders);
      const nlohmann::json j = {
          {"file", o_.video.file},
          {"snapshot", o_.video.snapshot},
          {"frames", vs.frames},
          {"renders", vs.renders},
          {"size", std::to_string(o_.video.width) + "x" + std::to_string(o_.video.height)},
          {"fps", o_.video.fps},
          {"slowdown", o_.video.slowdown},
          {"render_ms_per_frame", vs.render_ms / renders},
          {"overlay_ms_per_frame", vs.overlay_ms / renders},
          {"write_ms_per_frame", vs.write_ms / renders},
          {"run_wait_ms", vs.wait_ms},
          {"renderer", vs.renderer}};
      if (!o_.video.file.empty())
        std::cout << "video: " << o_.video.file << " (" << vs.frames << " frames, "
                  << shortNumber(vs.render_ms / renders) << " ms render per frame)\n";
      if (!o_.video.snapshot.empty()) std::cout << "snapshot: " << o_.video.snapshot << "\n";
      return j;
    } catch (const std::exception& e) {
      const std::string what = oneLine(e.what());
      noteOutputFailure((o_.video.file.empty()
                             ? "the snapshot " + o_.video.snapshot
                             : "the video " + o_.video.file +
                                   (o_.video.snapshot.empty()
                                        ? std::string()
                                        : " (and the snapshot " + o_.video.snapshot + ")")) +
                        " was not made: " + what);
      return {{"file", o_.video.file}, {"snapshot", o_.video.snapshot}, {"error", what}};
    }
  }
  std::string key() const override { return "video"; }

 private:
  const ScenarioRun& run_;
  const CommonOptions& o_;
  std::unique_ptr<viz::VideoRecorder> video_;
  std::string error_;  ///< why a frame failed, "" while all is well
};

}  // namespace
#endif

std::vector<RunObserverFactory> scenarioObservers(const CommonOptions& o) {
  std::vector<RunObserverFactory> out;
#ifdef SHEARER_HAVE_VIZ
  if (o.video.enabled())
    out.push_back([&o](const ScenarioRun& run) -> std::unique_ptr<RunObserver> {
      return std::make_unique<VideoObserver>(run, o);
    });
#else
  (void)o;
#endif
  return out;
}

void addSteadyCutFlags(CLI::App& app, SteadyCutFlags& f) {
  app.add_option("--settle", f.settle, "statistics are taken after this time, s")
      ->check(finiteNumber())
      ->check(CLI::Range(0.0, 600.0))
      ->capture_default_str();
  addDiagnosticsFlags(app, f.diagnostics);
}

nlohmann::json runSteadyCut(const CommonOptions& o, const SteadyCutFlags& f) {
  ScenarioRun run = prepareRun(o);
  // No traces in memory unless a diagnostic asks for them: memory stays flat however long
  // the run.
  const double stats_from = std::min(f.settle, 0.5 * o.duration);
  const std::vector<std::string> traces = runDiagnosticsTraces(f.diagnostics);
  // Every input is checked before the folder's first write.
  if (const std::string why = runDiagnosticsProblem(f.diagnostics, run.model, o.output_rate, 1.0);
      !why.empty())
    throw InputError(why);
  checkTraceNames(*run.train, traces);
  prepareOutputFolder(o.out);
  writeResolvedModel(run, o);
  RecordedRun rec = runAndRecord(run, o, stats_from, {}, traces, {}, scenarioObservers(o));
  nlohmann::json j = summaryBase("steady_cut", o, run, rec);
  if (!traces.empty())
    j["diagnostics"] = writeRunDiagnostics(rec, run.model, f.diagnostics, o.out, stats_from);
  j["operating_point"] = {{"n_m_rpm", run.model.op.w_m * 60 / (2 * kPi)},
                          {"v_q_m_min", run.model.op.v_q * 60},
                          {"seam", run.model.op.hard ? "hard" : "soft"},
                          {"M_d_goktan_Nm", run.train->calcOperatingLoad()}};
  writeSummary(j, o);
  return j;
}

}  // namespace shearer
