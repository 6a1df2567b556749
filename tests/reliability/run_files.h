// Helpers of the reliability tests: a scenario executable run as a subprocess in a folder of
// its own, and checks of the files it leaves behind.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace shearer::test {

/// An empty folder for one test under the system's temporary folder (any previous content
/// removed), named after the test and the process.
std::string freshDir(const std::string& name);

/// Path of a scenario executable in the build tree (SHEARER_BIN_DIR).
std::string executable(const std::string& name);

/// Result of a finished subprocess.
struct ProcessResult {
  int exit_code = -1;  ///< exit status, or -1 when it did not exit normally
  std::string out;     ///< its stdout
  std::string err;     ///< its stderr
};

/// Runs `exe` with the argument vector `args` (no shell, src/sim/child_process.h), its
/// stdout and stderr captured, and waits for it. Creates no file.
ProcessResult runProcess(const std::string& exe, const std::vector<std::string>& args);
/// The same; `dir` is not used (the streams were once files in it).
ProcessResult runProcess(const std::string& exe, const std::vector<std::string>& args,
                         const std::string& dir);

/// Starts `exe` with `args` in the background (no shell), stdout to /dev/null and stderr to
/// `err_file`; returns its process id.
int startProcess(const std::string& exe, const std::vector<std::string>& args,
                 const std::string& err_file);

/// Waits until the CSV at `csv_path` holds data rows, at most `timeout_s` seconds. Returns
/// false when the time ran out or the process `pid` ended first (then *ended is set).
bool waitForRows(int pid, const std::string& csv_path, double timeout_s, bool* ended);

/// Waits for process `pid` to end, at most `timeout_s` seconds (then kills it with SIGKILL).
/// Returns its wait status, or -1 when it had to be killed.
int waitForExit(int pid, double timeout_s);

/// What a timeseries.csv holds, as far as validity goes.
struct CsvCheck {
  bool readable = false;
  std::size_t fields = 0;          ///< fields of the header
  std::size_t rows = 0;            ///< data rows
  std::size_t bad_rows = 0;        ///< rows with another number of fields or a non-number
  bool ends_with_newline = false;  ///< the last row is complete
  std::vector<std::string> header;
  double first_time = 0;  ///< time_s of the first row, s
  double last_time = 0;   ///< time_s of the last row, s
};

/// Reads and checks a CSV written by the recorder (first column time_s).
CsvCheck checkCsv(const std::string& path);

/// Parses a JSON file (throws when it cannot be read or parsed).
nlohmann::json readJson(const std::string& path);

/// The data rows of a CSV, split at the commas (the header dropped).
std::vector<std::vector<std::string>> rowsOf(const std::string& path);

/// Whole file as bytes ("" when it cannot be read).
std::string readBytes(const std::string& path);

}  // namespace shearer::test
