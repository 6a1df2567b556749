// Streaming recorders (CSV; HDF5 in sim/hdf5_recorder.h) of named signals, with running statistics
// per column.
#pragma once

#include <Simbody.h>

#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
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

/// The unit of a column named symbol_unit, from its suffix: "s", "r/min", "N m", "N", "A",
/// "Wb", "W", "Hz", "m/min", "mm", "rad/s^2"; "1" (dimensionless) for a name without a
/// unit suffix (a switch state "S_a", a "sector").
std::string columnUnit(const std::string& name);

/// The time-series formats a run writes (--format): "csv" (timeseries.csv, CsvRecorder) or
/// "hdf5" (timeseries.h5, Hdf5Recorder in sim/hdf5_recorder.h).
const std::vector<std::string>& timeseriesFormats();

/// The file name a run of format `format` writes into its output folder: "timeseries.csv"
/// or "timeseries.h5". Throws std::invalid_argument for another format.
std::string timeseriesFile(const std::string& format);

/// Streams one row of named signals per output sample to a file as the run goes, so that a
/// run that stops early keeps every row it produced. The getters are evaluated here; the
/// derived class stores the row.
class Recorder {
 public:
  Recorder(std::string path, std::vector<Column> columns);
  virtual ~Recorder() = default;
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Appends the row for state `s` (realized to Acceleration by the caller).
  void write(const SimTK::State& s);
  /// Hands every buffered row to the file.
  virtual void flush() = 0;
  /// Column index by name, -1 when absent.
  int find(const std::string& name) const;
  const std::vector<Column>& columns() const { return columns_; }
  /// Last row written (same order as columns()).
  const std::vector<double>& lastRow() const { return row_; }
  long rows() const { return rows_; }
  const std::string& path() const { return path_; }

 protected:
  /// Stores row_, the row number rows_ (0-based) of the file.
  virtual void append() = 0;

  std::string path_;
  std::vector<Column> columns_;
  std::vector<double> row_;
  long rows_ = 0;
};

/// The recorder of format `format` (timeseriesFormats()) writing `dir`/timeseriesFile(format).
std::unique_ptr<Recorder> makeRecorder(const std::string& format, const std::string& dir,
                                       std::vector<Column> columns);

/// Writes one CSV row per call. Rows are handed to the OS every `flush_rows` rows, when the
/// buffer fills and on close, always as whole rows in one write() each, so the file ends on
/// a whole row even when the process is killed (SIGKILL). Numbers are written as printf's
/// %.9g would write them (std::to_chars, same text).
class CsvRecorder : public Recorder {
 public:
  CsvRecorder(const std::string& path, std::vector<Column> columns, int flush_rows = 2000);
  ~CsvRecorder() override;

  void flush() override;

 private:
  void append() override;
  /// Writes buffer_ to the file and empties it.
  void drain();
  /// Writes `size` bytes to the file, retrying short writes; throws on an error.
  void writeAll(const char* data, std::size_t size);

  std::vector<char> buffer_;  ///< formatted rows not yet written
  std::size_t used_ = 0;      ///< bytes of buffer_ in use
  int fd_ = -1;
  int flush_rows_;
};

}  // namespace shearer
