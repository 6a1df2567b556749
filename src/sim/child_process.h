// Child processes started from an argument vector (posix_spawn), never through a shell: no
// character of an argument (a space, ';', a quote, '$(...)', a backquote) is interpreted.
// The figure scripts and the test harness's runs start this way.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace shearer {

/// Where a child's standard output or standard error goes.
struct ChildStream {
  enum class Kind {
    Inherit,  ///< the parent's stream, passed through
    Discard,  ///< /dev/null
    Capture,  ///< read into ChildResult::out or ::err (runChild only)
    File,     ///< the file `path`, created or truncated
  };
  Kind kind = Kind::Inherit;
  std::string path;  ///< the file of Kind::File

  static ChildStream inherit() { return {}; }
  static ChildStream discard() { return {Kind::Discard, {}}; }
  static ChildStream capture() { return {Kind::Capture, {}}; }
  static ChildStream file(const std::string& path) { return {Kind::File, path}; }
};

/// The standard streams of a child (standard input is always the parent's).
struct ChildOptions {
  ChildStream out;  ///< standard output
  ChildStream err;  ///< standard error
};

/// How a child ended.
struct ChildResult {
  bool started = false;     ///< false: it could not be started (start_error says why)
  std::string start_error;  ///< "cannot start PATH: reason" when it did not start
  int exit_code = -1;       ///< its exit status when it exited normally, else -1
  int signal = 0;           ///< the signal that ended it, else 0
  std::string out;          ///< its standard output, when captured
  std::string err;          ///< its standard error, when captured

  /// Started, exited, and with status 0.
  bool succeeded() const { return started && exit_code == 0; }
  /// "exit status 1", "ended by signal 9 (Killed)", or start_error.
  std::string describe() const;
};

/// Runs argv[0] (a path: no PATH search) with the arguments argv[1..] and the parent's
/// environment, and waits for it. Never throws for a child that cannot start or fails: the
/// result says so. Throws std::invalid_argument for an empty argv.
ChildResult runChild(const std::vector<std::string>& argv, const ChildOptions& streams = {});

/// Starts argv[0] like runChild without waiting; returns its process id, for waitpid. Capture
/// is not available here (std::invalid_argument). Throws std::runtime_error "cannot start
/// PATH: reason" when it cannot be started.
pid_t startChild(const std::vector<std::string>& argv, const ChildOptions& streams = {});

/// Turns a wait status (waitpid) into `r`'s exit_code and signal.
void setEndOf(ChildResult& r, int wait_status);

}  // namespace shearer
