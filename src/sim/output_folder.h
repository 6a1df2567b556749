// One run per output folder: the exclusive lock a run holds on its --out folder for its whole
// life, and the output set of each executable, the files a run removes when an earlier run
// left them (README.md, "Outputs").
#pragma once

#include <sys/types.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace shearer {

class DriveTrain;

/// The files an executable writes into its --out folder, as paths relative to the folder
/// ("timeseries.csv", "healthy/summary.json"). A run removes these, and nothing else, when
/// it starts writing.
using OutputSet = std::vector<std::string>;

/// The output set of executable `name`: steady_cut, scheme1, scheme2, coordinated,
/// closed_loop, compare, fault_study, modal, mesh_stiffness, calibrate, motor_bench, sweep
/// (none: a sweep resumes from what its folder holds) and "sweep merge". Declared here once
/// for every executable and the Python module's runs. Throws std::invalid_argument for
/// another name.
const OutputSet& outputSetOf(const std::string& name);

/// Name of the lock file inside a held folder; it holds the holder's process id.
inline constexpr const char* kOutputLockFile = ".shearer-run.lock";

/// A run into a folder that another run holds: exit 2 in every executable (guardedMain maps
/// std::invalid_argument to kExitBadInput), ValueError in Python.
struct OutputFolderBusy : std::invalid_argument {
  OutputFolderBusy(const std::string& what, long holder)
      : std::invalid_argument(what), holder_pid(holder) {}
  long holder_pid;  ///< process id of the holder, -1 when it could not be read
};

/// The exclusive lock on an output folder, for the life of this object.
///
/// The constructor creates the folder when it is missing and locks the file kOutputLockFile
/// in it with flock(LOCK_EX | LOCK_NB), writing this process's id into it. The lock belongs
/// to the open file: the kernel releases it when the process ends however it ends (a killed
/// run leaves no stale lock), and a second lock on the same file conflicts even within one
/// process (two Python threads). Nothing else is touched until prepare().
///
/// The destructor removes the lock file and releases the lock. When prepare() was never
/// called (the run was refused before writing), it also removes the folders it created, so
/// that a refusal leaves nothing behind.
class OutputFolder {
 public:
  /// Locks `dir` for a run of output set `set`. Throws OutputFolderBusy, naming the folder
  /// and the holder's process id, when another run holds it; std::invalid_argument when
  /// `dir` is empty or an existing file; std::runtime_error when it cannot be created or
  /// locked.
  OutputFolder(const std::string& dir, OutputSet set);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// Removes what an earlier run left of the output set: each listed regular file, then
  /// each subfolder of the set that this leaves empty. Files outside the set (a user's own)
  /// stay. Called once before the run's first write; later calls do nothing.
  void prepare();

  /// The folder, absolute and normalized.
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  OutputSet set_;
  std::vector<std::string> created_;  ///< folders the constructor created, outermost first
  int fd_ = -1;
  bool prepared_ = false;
};

/// Calls prepare() of the OutputFolder of this process that holds `dir` or a folder above
/// it; does nothing when none does (a run used as a library, without a lock). The scenario
/// code calls it right before its first write, after every input is checked.
void prepareOutputFolder(const std::string& dir);

/// Checks that every name in `traces` is a column of `train` (src/sim/columns.h), as
/// runAndRecord does, so that a bad name is refused before the output folder is written.
/// Throws std::invalid_argument "no signal 'NAME' to keep as a trace".
void checkTraceNames(const DriveTrain& train, const std::vector<std::string>& traces);

}  // namespace shearer
