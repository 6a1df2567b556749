// Streaming CSV recorder of named signals, with running statistics per column.
#pragma once

#include <Simbody.h>

#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace shearer {

/// One output column: name with its unit suffix (symbol_unit, e.g. "n_m_rpm") and getter.
struct Column {
  std::string name;
  std::function<double(const SimTK::State&)> get;
};

/// Mean, RMS about the mean, min and max of a column over a time window. A window that
/// holds no value has count 0 and "no data": every figure NaN (summary.json writes null and
/// `why`), never 0.
struct ColumnStats {
  static constexpr double kNoData = std::numeric_limits<double>::quiet_NaN();
  double mean = kNoData, rms_fluct = kNoData;  ///< in the column's unit
  double min = kNoData, max = kNoData;         ///< in the column's unit
  double t_min = kNoData, t_max = kNoData;     ///< times of min and max, s
  long count = 0;                              ///< values taken
  /// Why there is no data (count 0): the window and what it missed; "" otherwise.
  std::string why;
  /// True when the window held at least one value.
  bool has() const { return count > 0; }
};

/// Welford accumulator of one signal.
class RunningStats {
 public:
  /// One value x at time t (s).
  void add(double t, double x);
  /// The statistics so far; with no value yet, "no data" with the reason `why_empty`.
  ColumnStats get(const std::string& why_empty = "no value in the window") const;

 private:
  long n_ = 0;
  double mean_ = 0, m2_ = 0;
  double min_ = std::numeric_limits<double>::infinity();
  double max_ = -std::numeric_limits<double>::infinity();
  double t_min_ = 0, t_max_ = 0;
};

/// Writes one CSV row per call as the run goes, so a run that stops early keeps every row
/// it produced. Rows are handed to the OS every `flush_rows` rows, when the buffer fills and
/// on close, always as whole rows in one write() each, so the file ends on a whole row even
/// when the process is killed (SIGKILL). Numbers are written as printf's %.9g would write
/// them (std::to_chars, same text).
class CsvRecorder {
 public:
  CsvRecorder(const std::string& path, std::vector<Column> columns, int flush_rows = 2000);
  ~CsvRecorder();
  CsvRecorder(const CsvRecorder&) = delete;
  CsvRecorder& operator=(const CsvRecorder&) = delete;

  /// Appends the row for state `s` (realized to Acceleration by the caller).
  void write(const SimTK::State& s);
  /// Hands every buffered row to the OS.
  void flush();
  /// Column index by name, -1 when absent.
  int find(const std::string& name) const;
  const std::vector<Column>& columns() const { return columns_; }
  /// Last row written (same order as columns()).
  const std::vector<double>& lastRow() const { return row_; }
  long rows() const { return rows_; }
  const std::string& path() const { return path_; }

 private:
  /// Formats row_ at the end of buffer_.
  void appendRow();
  /// Writes buffer_ to the file and empties it.
  void drain();
  /// Writes `size` bytes to the file, retrying short writes; throws on an error.
  void writeAll(const char* data, std::size_t size);

  std::string path_;
  std::vector<Column> columns_;
  std::vector<double> row_;
  std::vector<char> buffer_;  ///< formatted rows not yet written
  std::size_t used_ = 0;      ///< bytes of buffer_ in use
  int fd_ = -1;
  int flush_rows_;
  long rows_ = 0;
};

}  // namespace shearer
