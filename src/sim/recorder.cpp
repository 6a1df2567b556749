#include "sim/recorder.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace shearer {
namespace {

/// Longest text of one number at %.9g: sign, 9 digits, point, exponent e-308.
constexpr std::size_t kNumberChars = 24;
/// Buffered bytes that trigger a write to the file.
constexpr std::size_t kBlockBytes = 1 << 16;
/// Significant digits of every number written.
constexpr int kDigits = 9;

}  // namespace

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
    : path_(path),
      columns_(std::move(columns)),
      row_(columns_.size()),
      buffer_(kBlockBytes + columns_.size() * (kNumberChars + 1) + 1),
      flush_rows_(flush_rows) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write " + path);
  for (std::size_t i = 0; i < columns_.size(); ++i)
    std::fprintf(file_, "%s%s", i ? "," : "", columns_[i].name.c_str());
  std::fputc('\n', file_);
  std::fflush(file_);
}

CsvRecorder::~CsvRecorder() {
  if (!file_) return;
  drain();
  std::fclose(file_);
}

void CsvRecorder::write(const SimTK::State& s) {
  for (std::size_t i = 0; i < columns_.size(); ++i) row_[i] = columns_[i].get(s);
  appendRow();
  if (++rows_ % flush_rows_ == 0)
    flush();
  else if (used_ >= kBlockBytes)
    drain();
}

void CsvRecorder::appendRow() {
  // std::to_chars with a precision formats exactly as printf("%.9g") does (C++17
  // [utility.to.chars]), without the locale and format-string work of printf.
  char* p = buffer_.data() + used_;
  char* const end = buffer_.data() + buffer_.size();
  for (std::size_t i = 0; i < row_.size(); ++i) {
    if (i) *p++ = ',';
    p = std::to_chars(p, end, row_[i], std::chars_format::general, kDigits).ptr;
  }
  *p++ = '\n';
  used_ = static_cast<std::size_t>(p - buffer_.data());
}

void CsvRecorder::drain() {
  if (used_ > 0) std::fwrite(buffer_.data(), 1, used_, file_);
  used_ = 0;
}

void CsvRecorder::flush() {
  drain();
  std::fflush(file_);
}

int CsvRecorder::find(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace shearer
