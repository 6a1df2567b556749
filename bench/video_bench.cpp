// video_bench: what --video costs a scenario run, as a user sees it. It runs the scenario
// executable (scheme1 by default) as a child process, alternately without and with --video at
// the defaults (1280x720, 30 fps, slowdown 10), and prints for each pair the wall and CPU times
// of the whole process (ffmpeg included), then the medians, the median of the pair ratios, and
// the renderer's own figures from summary.json. See bench/README.md, "Video".
#include <sys/resource.h>
#include <sys/wait.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/child_process.h"

namespace {

using nlohmann::json;

/// One whole-process run of the scenario.
struct Run {
  double wall_s = 0;       ///< wall time from start to exit, s
  double cpu_s = 0;        ///< user + system CPU time of the process and its children, s
  double peak_rss_mb = 0;  ///< peak resident memory of the largest process of the tree, MB
  json video;              ///< summary.json's "video" (null without --video)
};

double seconds(const timeval& t) {
  return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
}

/// Runs argv and waits for it; throws std::runtime_error unless it exits with status 0.
Run runTimed(const std::vector<std::string>& argv, const std::string& out_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = shearer::startChild(argv, {shearer::ChildStream::discard(), {}});
  int status = 0;
  rusage u{};
  // wait4 gives the child's usage with that of the children it waited for (ffmpeg).
  while (wait4(pid, &status, 0, &u) < 0)
    if (errno != EINTR) throw std::runtime_error("video_bench: wait4 failed");
  Run r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  shearer::ChildResult end;
  end.started = true;
  shearer::setEndOf(end, status);
  if (!end.succeeded())
    throw std::runtime_error("video_bench: " + argv[0] + " " + end.describe() +
                             "; no figures for this run (its output: " + out_dir + ")");
  r.cpu_s = seconds(u.ru_utime) + seconds(u.ru_stime);
  r.peak_rss_mb = static_cast<double>(u.ru_maxrss) / 1024.0;  // kB on Linux
  std::ifstream in(std::filesystem::path(out_dir) / "summary.json");
  if (!in) throw std::runtime_error("video_bench: no summary.json in " + out_dir);
  const json summary = json::parse(in);
  if (summary.contains("video")) r.video = summary["video"];
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "video_bench: wall and CPU time of a scenario run with --video against the same run "
      "without, in alternating pairs of whole-process runs (bench/README.md, \"Video\")"};
  // Default: scheme1 of the same build tree (this program lives in its bench/ folder).
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  std::string exe =
      ((ec ? std::filesystem::path(argv[0]) : self).parent_path().parent_path() / "scheme1")
          .string();
  double duration = 6.0;
  int pairs = 5;
  std::string out = (std::filesystem::temp_directory_path() / "shearer_video_bench").string();
  bool keep = false;
  app.add_option("--exe", exe, "scenario executable to run (a path)")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--duration", duration, "simulated time of each run, s")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  app.add_option("--pairs", pairs, "pairs of runs (without, with --video)")
      ->check(CLI::Range(1, 50))
      ->capture_default_str();
  app.add_option("--out", out, "folder for the runs' output folders and videos")
      ->capture_default_str();
  app.add_flag("--keep", keep, "keep the videos (else each is deleted once measured)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  // Line-buffered even into a file, so that the pairs printed survive an interrupted run.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  try {
    std::filesystem::create_directories(out);
    // One record a run as it ends, so that an interrupted bench keeps what it measured.
    const std::string log_path = (std::filesystem::path(out) / "runs.jsonl").string();
    std::ofstream log(log_path, std::ios::trunc);
    if (!log) throw std::runtime_error("video_bench: cannot write " + log_path);
    char dur[32];
    std::snprintf(dur, sizeof dur, "%.6g", duration);
    std::vector<double> wall_off, wall_on, cpu_off, cpu_on, ratios, rss_on;
    std::vector<double> frames, render_ms, overlay_ms, write_ms, wait_s;
    std::printf("%s --duration %s --no-figures --no-progress [--video F.mp4] --out D\n",
                exe.c_str(), dur);
    std::printf("%4s %10s %10s %9s %10s %10s\n", "pair", "off wall s", "on wall s", "ratio",
                "off CPU s", "on CPU s");
    for (int p = 0; p < pairs; ++p) {
      Run run[2];
      for (int with = 0; with < 2; ++with) {
        const std::string tag = (with ? "on_" : "off_") + std::to_string(p + 1);
        const std::string dir = (std::filesystem::path(out) / tag).string();
        const std::string video = (std::filesystem::path(out) / (tag + ".mp4")).string();
        std::vector<std::string> args = {
            exe, "--duration", dur, "--no-figures", "--no-progress", "--out", dir};
        if (with) args.insert(args.end(), {"--video", video});
        std::fprintf(stderr, "pair %d/%d: run %s video\n", p + 1, pairs, with ? "with" : "without");
        run[with] = runTimed(args, dir);
        log << json{{"pair", p + 1},
                    {"video", with == 1},
                    {"wall_s", run[with].wall_s},
                    {"cpu_s", run[with].cpu_s},
                    {"peak_rss_mb", run[with].peak_rss_mb},
                    {"summary_video", run[with].video}}
                   .dump()
            << "\n"
            << std::flush;
        if (with && !keep) std::filesystem::remove(video);
      }
      const json& v = run[1].video;
      if (v.is_null() || v.contains("error") || !v.contains("frames"))
        throw std::runtime_error(
            "video_bench: the run with --video made no video (" +
            (v.is_null() ? std::string("no \"video\" in summary.json") : v.dump()) + ")");
      wall_off.push_back(run[0].wall_s);
      wall_on.push_back(run[1].wall_s);
      cpu_off.push_back(run[0].cpu_s);
      cpu_on.push_back(run[1].cpu_s);
      ratios.push_back(run[1].wall_s / run[0].wall_s);
      rss_on.push_back(run[1].peak_rss_mb);
      frames.push_back(v["frames"].get<double>());
      render_ms.push_back(v["render_ms_per_frame"].get<double>());
      overlay_ms.push_back(v["overlay_ms_per_frame"].get<double>());
      write_ms.push_back(v["write_ms_per_frame"].get<double>());
      wait_s.push_back(v["run_wait_ms"].get<double>() / 1000.0);
      std::printf("%4d %10.2f %10.2f %9.2f %10.2f %10.2f\n", p + 1, run[0].wall_s, run[1].wall_s,
                  ratios.back(), run[0].cpu_s, run[1].cpu_s);
    }
    const double n_frames = median(frames);
    std::printf("median %8.2f %10.2f %9.2f %10.2f %10.2f   (ratio: median of the pair ratios)\n",
                median(wall_off), median(wall_on), median(ratios), median(cpu_off), median(cpu_on));
    std::printf(
        "video: %.0f frames; per frame (medians): %.2f ms of wall time added, %.2f ms of "
        "CPU added; render %.2f ms, overlay %.2f ms, write to ffmpeg %.2f ms on the "
        "render thread; the run waited %.2f s for the renderer; peak memory %.0f MB\n",
        n_frames, 1000 * (median(wall_on) - median(wall_off)) / n_frames,
        1000 * (median(cpu_on) - median(cpu_off)) / n_frames, median(render_ms), median(overlay_ms),
        median(write_ms), median(wait_s), median(rss_on));
    std::printf("records: %s\n", log_path.c_str());
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 4;
  }
  return 0;
}
