#include "video_flags.h"

#include <cstdio>
#include <string>

namespace shearer::viz {
namespace {

/// Parses "WxH" into even sizes in [16, 8192]; returns an error message or "".
std::string parseSize(const std::string& s, int& w, int& h) {
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
    return "expected WxH, e.g. 1280x720";
  if (w < 16 || h < 16 || w > 8192 || h > 8192) return "sizes must lie in [16, 8192] pixels";
  if (w % 2 || h % 2) return "sizes must be even (H.264 yuv420p)";
  return "";
}

}  // namespace

void addVideoFlags(CLI::App& app, VideoOptions& o) {
  const std::string group = "Video";
  const CLI::Validator partList(
      [](std::string& s) {
        try {
          PartSet::parse(s);
        } catch (const std::exception& e) {
          return std::string(e.what());
        }
        return std::string();
      },
      "LIST");
  app.add_option("--video", o.file, "write an H.264 MP4 of the run to FILE")->group(group);
  app.add_option("--video-fps", o.fps, "video frames per second")
      ->check(CLI::Range(1.0, 240.0))
      ->capture_default_str()
      ->group(group);
  app.add_option_function<std::string>(
         "--video-size",
         [&o](const std::string& s) {
           int w = 0, h = 0;
           parseSize(s, w, h);
           o.width = w;
           o.height = h;
         },
         "frame size WxH, pixels")
      ->check(CLI::Validator(
          [](std::string& s) {
            int w = 0, h = 0;
            return parseSize(s, w, h);
          },
          "WxH"))
      ->default_str(std::to_string(o.width) + "x" + std::to_string(o.height))
      ->group(group);
  app.add_option("--video-slowdown", o.slowdown, "slow motion: video seconds per simulated second")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(group);
  app.add_option("--video-start", o.t_start, "first simulated time in the video, s")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(group);
  app.add_option("--video-end", o.t_end,
                 "end of the video in simulated time, s (default: the run's end)")
      ->check(CLI::PositiveNumber)
      ->group(group);
  app.add_option_function<std::string>(
         "--video-view",
         [&o](const std::string& v) { o.view = v == "axial" ? View::Axial : View::Iso; },
         "main camera: axial (along the axes) or iso (from the front, above, right)")
      ->check(CLI::IsMember({"axial", "iso"}))
      ->default_str(o.view == View::Axial ? "axial" : "iso")
      ->group(group);
  app.add_option_function<std::string>(
         "--video-parts", [&o](const std::string& v) { o.parts = PartSet::parse(v); },
         "parts to show: motor,stages,sun,planets,ring,carrier,drum or all, gears, planetary")
      ->check(partList)
      ->default_str(o.parts.str())
      ->group(group);
  app.add_option_function<std::string>(
         "--video-focus", [&o](const std::string& v) { o.focus = PartSet::parse(v); },
         "parts the main camera frames (same names as --video-parts)")
      ->check(partList)
      ->default_str(o.focus.str())
      ->group(group);
  app.add_option("--snapshot", o.snapshot, "write a still image (PNG) at --snapshot-time")
      ->group(group);
  app.add_option("--snapshot-time", o.snapshot_time, "simulated time of the snapshot, s")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(group);
}

}  // namespace shearer::viz
