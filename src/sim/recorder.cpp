#include "sim/recorder.h"

#include <cmath>
#include <stdexcept>

namespace shearer {

void RunningStats::add(double t, double x) {
  ++n_;
  const double d = x - mean_;
  mean_ += d / n_;
  m2_ += d * (x - mean_);
  if (x < min_) {
    min_ = x;
    t_min_ = t;
  }
  if (x > max_) {
    max_ = x;
    t_max_ = t;
  }
}

ColumnStats RunningStats::get() const {
  ColumnStats s;
  s.count = n_;
  if (n_ == 0) return s;
  s.mean = mean_;
  s.rms_fluct = std::sqrt(m2_ / n_);
  s.min = min_;
  s.max = max_;
  s.t_min = t_min_;
  s.t_max = t_max_;
  return s;
}

CsvRecorder::CsvRecorder(const std::string& path, std::vector<Column> columns, int flush_rows)
    : path_(path), columns_(std::move(columns)), row_(columns_.size()), flush_rows_(flush_rows) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write " + path);
  for (std::size_t i = 0; i < columns_.size(); ++i)
    std::fprintf(file_, "%s%s", i ? "," : "", columns_[i].name.c_str());
  std::fputc('\n', file_);
  std::fflush(file_);
}

CsvRecorder::~CsvRecorder() {
  if (file_) std::fclose(file_);
}

void CsvRecorder::write(const SimTK::State& s) {
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    row_[i] = columns_[i].get(s);
    std::fprintf(file_, i ? ",%.9g" : "%.9g", row_[i]);
  }
  std::fputc('\n', file_);
  if (++rows_ % flush_rows_ == 0) std::fflush(file_);
}

void CsvRecorder::flush() {
  std::fflush(file_);
}

int CsvRecorder::find(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace shearer
