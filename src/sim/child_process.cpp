#include "sim/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace shearer {
namespace {

/// Closes the descriptors it holds when it goes out of scope.
struct Fds {
  int fd[4] = {-1, -1, -1, -1};  ///< out read, out write, err read, err write
  ~Fds() {
    for (int f : fd)
      if (f >= 0) ::close(f);
  }
  void close(int i) {
    if (fd[i] >= 0) ::close(fd[i]);
    fd[i] = -1;
  }
};

/// The file actions that route `s` to descriptor `target`; `pipe_write` is the write end
/// of its pipe for Capture.
void route(posix_spawn_file_actions_t* fa, const ChildStream& s, int target, int pipe_write) {
  switch (s.kind) {
    case ChildStream::Kind::Inherit:
      break;
    case ChildStream::Kind::Discard:
      posix_spawn_file_actions_addopen(fa, target, "/dev/null", O_WRONLY, 0);
      break;
    case ChildStream::Kind::File:
      posix_spawn_file_actions_addopen(fa, target, s.path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                       0644);
      break;
    case ChildStream::Kind::Capture:
      posix_spawn_file_actions_adddup2(fa, pipe_write, target);
      break;
  }
}

/// Spawns argv with the streams; the pipes of captured streams are made in `fds`. Returns 0
/// and sets *pid, or the error number.
int spawn(const std::vector<std::string>& argv, const ChildOptions& o, Fds& fds, pid_t* pid) {
  if (argv.empty()) throw std::invalid_argument("runChild: no program given");
  const ChildStream* streams[2] = {&o.out, &o.err};
  for (int k = 0; k < 2; ++k)
    if (streams[k]->kind == ChildStream::Kind::Capture && ::pipe2(&fds.fd[2 * k], O_CLOEXEC) != 0)
      return errno;
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  route(&fa, o.out, STDOUT_FILENO, fds.fd[1]);
  route(&fa, o.err, STDERR_FILENO, fds.fd[3]);
  const int rc = ::posix_spawn(pid, argv[0].c_str(), &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc;
}

std::string cannotStart(const std::string& path, int error) {
  return "cannot start " + path + ": " + std::strerror(error);
}

}  // namespace

std::string ChildResult::describe() const {
  if (!started) return start_error;
  if (exit_code >= 0) return "exit status " + std::to_string(exit_code);
  if (signal > 0)
    return "ended by signal " + std::to_string(signal) + " (" + ::strsignal(signal) + ")";
  return "ended for an unknown reason";
}

void setEndOf(ChildResult& r, int wait_status) {
  if (WIFEXITED(wait_status)) r.exit_code = WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) r.signal = WTERMSIG(wait_status);
}

ChildResult runChild(const std::vector<std::string>& argv, const ChildOptions& streams) {
  ChildResult r;
  Fds fds;
  pid_t pid = 0;
  if (const int rc = spawn(argv, streams, fds, &pid); rc != 0) {
    r.start_error = cannotStart(argv[0], rc);
    return r;
  }
  r.started = true;
  fds.close(1);
  fds.close(3);
  // Both pipes are read as they fill: a child that writes much to one while the parent
  // waits on the other would block otherwise.
  std::string* sink[2] = {&r.out, &r.err};
  for (;;) {
    pollfd p[2];
    nfds_t n = 0;
    int which[2];
    for (int k = 0; k < 2; ++k)
      if (fds.fd[2 * k] >= 0) {
        p[n] = {fds.fd[2 * k], POLLIN, 0};
        which[n++] = k;
      }
    if (n == 0) break;
    if (::poll(p, n, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (nfds_t i = 0; i < n; ++i) {
      if (!(p[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[4096];
      const ssize_t got = ::read(p[i].fd, buf, sizeof buf);
      if (got > 0)
        sink[which[i]]->append(buf, static_cast<std::size_t>(got));
      else if (got == 0 || errno != EINTR)
        fds.close(2 * which[i]);
    }
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return r;
  setEndOf(r, status);
  return r;
}

pid_t startChild(const std::vector<std::string>& argv, const ChildOptions& streams) {
  if (streams.out.kind == ChildStream::Kind::Capture ||
      streams.err.kind == ChildStream::Kind::Capture)
    throw std::invalid_argument("startChild: a stream cannot be captured; use a file");
  Fds fds;
  pid_t pid = 0;
  if (const int rc = spawn(argv, streams, fds, &pid); rc != 0)
    throw std::runtime_error(cannotStart(argv[0], rc));
  return pid;
}

}  // namespace shearer
