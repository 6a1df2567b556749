// The HDF5 recorder of a run (--format hdf5, timeseries.h5): one chunked dataset of float64
// per column, named as the CSV header, with its unit as an attribute; the file is written in
// HDF5's single-writer/multiple-reader (SWMR) mode so that a run killed outright leaves a file
// readable up to its last flushed block (docs/output_formats.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/recorder.h"

namespace shearer {

/// Writes the rows of a run to an HDF5 file as they come: `/<column name>` is a 1-D float64
/// dataset per column (the full doubles, not 9 digits) with a string attribute "unit"
/// (columnUnit()). Every `flush_rows` rows, and on flush() and close, the buffered rows are
/// appended (H5Dset_extent, H5Dwrite, H5Dflush) to every column, the first column (time)
/// last: a row whose time is in the file has every column on the file, so a reader that
/// takes the rows of the first column (readTimeseriesH5 in viz/timeseries_io.py) reads whole
/// rows even after a SIGKILL. A killed file stays marked open for writing: open it with
/// SWMR read (h5py: swmr=True), or clear the mark with `h5clear -s timeseries.h5`.
class Hdf5Recorder : public Recorder {
 public:
  /// Creates `path` (replacing a file there) with the datasets of `columns`, and starts
  /// SWMR writing. Throws std::runtime_error naming the file when HDF5 fails.
  Hdf5Recorder(const std::string& path, std::vector<Column> columns, int flush_rows = 2000);
  ~Hdf5Recorder() override;

  void flush() override;

 private:
  void append() override;
  /// Closes the datasets and the file.
  void close();

  // HDF5 identifiers (hid_t, 64 bits since HDF5 1.10): hdf5.h stays out of this header.
  std::int64_t file_ = -1;
  std::vector<std::int64_t> datasets_;       ///< one per column
  std::vector<std::vector<double>> buffer_;  ///< rows not yet written, per column
  unsigned long long written_ = 0;           ///< rows on the file
  int flush_rows_;
};

/// Stores `summary_json` (the text of summary.json) as the string attribute "summary" of the
/// root group of the HDF5 file `path`, replacing an earlier one. The file must be closed by
/// its recorder. Throws std::runtime_error naming the file when HDF5 fails.
void attachSummary(const std::string& path, const std::string& summary_json);

}  // namespace shearer
