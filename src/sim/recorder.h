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

/// Mean, RMS about the mean, min and max of a column over a time window.
struct ColumnStats {
  double mean = 0, rms_fluct = 0, min = 0, max = 0, t_min = 0, t_max = 0;
  long count = 0;
};

/// Welford accumulator of one signal.
class RunningStats {
 public:
  void add(double t, double x);
  ColumnStats get() const;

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
