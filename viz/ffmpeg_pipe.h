// Raw frames (bgr24: 3 bytes a pixel, blue first, as an Image holds them) through a pipe into
// the ffmpeg command line, encoded as H.264 (libx264, preset ultrafast, CRF 23, one thread) in
// yuv420p, in an MP4 file.
#pragma once

#include <sys/types.h>

#include <string>

namespace shearer::viz {

class FfmpegPipe {
 public:
  /// Starts ffmpeg writing `file` from width x height bgr24 frames at `fps` frames per
  /// second. ffmpeg runs in its own process group, so a Ctrl-C meant for the run does not cut
  /// the video short: finish() still closes it properly. The program is "ffmpeg" on PATH, or
  /// the environment variable SHEARER_FFMPEG. Throws std::runtime_error if it cannot start.
  FfmpegPipe(const std::string& file, int width, int height, double fps);
  /// Closes the pipe and waits for ffmpeg (errors are ignored here: call finish()).
  ~FfmpegPipe();
  FfmpegPipe(const FfmpegPipe&) = delete;
  FfmpegPipe& operator=(const FfmpegPipe&) = delete;

  /// Writes one frame of width * height * 3 bytes, top row first, blue first in each pixel
  /// (Image::data()). Throws std::runtime_error when ffmpeg has gone.
  void write(const unsigned char* bgr);
  /// Ends the stream and waits for ffmpeg; throws std::runtime_error if it failed.
  void finish();

 private:
  int fd_ = -1;
  pid_t pid_ = -1;
  std::size_t frame_bytes_ = 0;
  std::string file_;
};

}  // namespace shearer::viz
