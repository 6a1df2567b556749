#include "video_flags.h"

#include <string>

namespace shearer::viz {
namespace {

/// Smallest frame side, pixels (the overlay's text needs it).
constexpr int kMinSide = 16;
/// Largest frame side, pixels: 4096, the widest frame of H.264 level 5.1.
constexpr int kMaxSide = 4096;
/// Largest frame, pixels: 3840 x 2160 (4K UHD). A frame costs about 100 bytes per pixel in
/// flight (the GL colour and depth buffers, the overlay, the frames queued for the encoder
/// and ffmpeg's own), and 8192 x 8192 took 6.5 GB and 1.3 s per frame; at 8.3 Mpixel a run
/// holds well under 1 GB, so two runs at once (a sweep on 2 cores) fit a 24 GiB machine
/// with room for the simulation, and a frame renders in about 0.2 s on 2 cores.
constexpr long kMaxPixels = 3840L * 2160L;

/// Parses "WxH" into even sizes of at most kMaxSide and kMaxPixels; returns an error message
/// or "".
std::string parseSize(const std::string& s, int& w, int& h) {
  const auto x = s.find_first_of("xX");
  const std::string sw = s.substr(0, x), sh = x == std::string::npos ? "" : s.substr(x + 1);
  auto digits = [](const std::string& t) {
    return !t.empty() && t.size() <= 6 && t.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(sw) || !digits(sh)) return "expected WxH in decimal pixels, e.g. 1280x720";
  w = std::stoi(sw);
  h = std::stoi(sh);
  if (w < kMinSide || h < kMinSide || w > kMaxSide || h > kMaxSide)
    return "sizes must lie in [" + std::to_string(kMinSide) + ", " + std::to_string(kMaxSide) +
           "] pixels";
  if (static_cast<long>(w) * h > kMaxPixels)
    return std::to_string(w) + "x" + std::to_string(h) +
           " is more than 3840x2160 pixels in total (memory and time per frame)";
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
