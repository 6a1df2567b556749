#include "ffmpeg_pipe.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace shearer::viz {
namespace {

/// Pipe buffer asked for, bytes (the default maximum for an unprivileged process).
constexpr int kPipeBytes = 1 << 20;
/// x264 speed preset. ultrafast costs about a third of the CPU of veryfast on these frames
/// (1280x720: about 2.5 ms against 7 ms a frame), which matters when the encoder shares two
/// cores with the run and the renderer; the price is a larger file (viz/README.md, "Cost").
constexpr const char* kPreset = "ultrafast";
/// x264 constant rate factor (quality; lower is better). With ultrafast, 23 (x264's default)
/// keeps a higher PSNR than veryfast at CRF 20 did on the same frames (about 50 dB against
/// 48 dB) at three times the bytes.
constexpr const char* kCrf = "23";
/// x264 threads. One: at about 3 ms a frame it keeps far ahead of the renderer, and its
/// frame threads cost a fifth more CPU in all (1.21 s against 0.96 s for 300 frames).
constexpr const char* kEncoderThreads = "1";

}  // namespace

FfmpegPipe::FfmpegPipe(const std::string& file, int width, int height, double fps)
    : frame_bytes_(static_cast<std::size_t>(width) * height * 3), file_(file) {
  // bgr24 in: ffmpeg's only unscaled converter to yuv420p from packed RGB (a third of the
  // CPU of its general path from rgb24 or rgba).
  if (width % 2 || height % 2)
    throw std::invalid_argument("video: width and height must be even for yuv420p");
  const char* env = std::getenv("SHEARER_FFMPEG");
  const std::string exe = env && *env ? env : "ffmpeg";
  char rate[32], size[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  std::snprintf(size, sizeof size, "%dx%d", width, height);
  std::vector<std::string> args = {exe,
                                   "-hide_banner",
                                   "-loglevel",
                                   "error",
                                   "-y",
                                   "-f",
                                   "rawvideo",
                                   "-pixel_format",
                                   "bgr24",
                                   "-video_size",
                                   size,
                                   "-framerate",
                                   rate,
                                   "-i",
                                   "-",
                                   "-c:v",
                                   "libx264",
                                   "-preset",
                                   kPreset,
                                   "-crf",
                                   kCrf,
                                   "-threads",
                                   kEncoderThreads,
                                   "-pix_fmt",
                                   "yuv420p",
                                   "-movflags",
                                   "+faststart",
                                   file};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  // Close-on-exec, so that no other child (a second video) holds the write end open.
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("video: pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  const int rc = posix_spawnp(&pid_, exe.c_str(), &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  close(fds[0]);
  if (rc != 0) {
    close(fds[1]);
    pid_ = -1;
    throw std::runtime_error("video: cannot start " + exe + " (" + std::strerror(rc) +
                             "); install the Debian package ffmpeg");
  }
  fd_ = fds[1];
  // A larger pipe (default 64 KiB) takes a frame in fewer writes and context switches; the
  // kernel may refuse or cap it, which only costs speed.
  fcntl(fd_, F_SETPIPE_SZ, kPipeBytes);
}

FfmpegPipe::~FfmpegPipe() {
  if (fd_ >= 0) close(fd_);
  if (pid_ > 0) {
    int status = 0;
    waitpid(pid_, &status, 0);
  }
}

void FfmpegPipe::write(const unsigned char* bgr) {
  if (fd_ < 0) throw std::runtime_error("video: write after finish");
  // A write into a pipe whose reader has died raises SIGPIPE, which would kill the whole
  // run: block it on this thread, and swallow it if it came, so that the error is reported.
  sigset_t pipe_set, old;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
  std::size_t done = 0;
  int err = 0;
  while (done < frame_bytes_) {
    const ssize_t n = ::write(fd_, bgr + done, frame_bytes_ - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      err = errno;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (err == EPIPE) {
    const timespec zero{0, 0};
    sigtimedwait(&pipe_set, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  if (err)
    throw std::runtime_error("video: ffmpeg stopped taking frames for " + file_ + " (" +
                             std::strerror(err) + ")");
}

void FfmpegPipe::finish() {
  if (fd_ >= 0) {
    close(fd_);
    fd_ = -1;
  }
  if (pid_ <= 0) return;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("video: ffmpeg failed writing " + file_);
}

}  // namespace shearer::viz
