#include "sim/recorder.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "sim/hdf5_recorder.h"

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

ColumnStats RunningStats::get(const std::string& why_empty) const {
  ColumnStats s;
  s.count = n_;
  if (n_ == 0) {
    s.why = why_empty;
    return s;
  }
  s.mean = mean_;
  s.rms_fluct = std::sqrt(m2_ / n_);
  s.min = min_;
  s.max = max_;
  s.t_min = t_min_;
  s.t_max = t_max_;
  return s;
}

std::string columnUnit(const std::string& name) {
  // Longest suffix first: "_m_min" before "_min"-free "_N", "_rad_s2" before "_s".
  static const std::pair<const char*, const char*> kSuffixes[] = {{"_rad_s2", "rad/s^2"},
                                                                  {"_m_min", "m/min"},
                                                                  {"_rpm", "r/min"},
                                                                  {"_Nm", "N m"},
                                                                  {"_Hz", "Hz"},
                                                                  {"_Wb", "Wb"},
                                                                  {"_mm", "mm"},
                                                                  {"_s", "s"},
                                                                  {"_N", "N"},
                                                                  {"_A", "A"},
                                                                  {"_W", "W"}};
  for (const auto& [suffix, unit] : kSuffixes) {
    const std::size_t n = std::strlen(suffix);
    if (name.size() > n && name.compare(name.size() - n, n, suffix) == 0) return unit;
  }
  return "1";
}

const std::vector<std::string>& timeseriesFormats() {
  static const std::vector<std::string> formats = {"csv", "hdf5"};
  return formats;
}

std::string timeseriesFile(const std::string& format) {
  if (format == "csv") return "timeseries.csv";
  if (format == "hdf5") return "timeseries.h5";
  throw std::invalid_argument("no time-series format '" + format + "' (csv or hdf5)");
}

Recorder::Recorder(std::string path, std::vector<Column> columns)
    : path_(std::move(path)), columns_(std::move(columns)), row_(columns_.size()) {}

void Recorder::write(const SimTK::State& s) {
  for (std::size_t i = 0; i < columns_.size(); ++i) row_[i] = columns_[i].get(s);
  append();
  ++rows_;
}

int Recorder::find(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i].name == name) return static_cast<int>(i);
  return -1;
}

std::unique_ptr<Recorder> makeRecorder(const std::string& format, const std::string& dir,
                                       std::vector<Column> columns) {
  const std::string path = dir + "/" + timeseriesFile(format);
  if (format == "hdf5") return std::make_unique<Hdf5Recorder>(path, std::move(columns));
  return std::make_unique<CsvRecorder>(path, std::move(columns));
}

CsvRecorder::CsvRecorder(const std::string& path, std::vector<Column> columns, int flush_rows)
    : Recorder(path, std::move(columns)),
      buffer_(kBlockBytes + columns_.size() * (kNumberChars + 1) + 1),
      flush_rows_(flush_rows) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  std::string header;
  for (std::size_t i = 0; i < columns_.size(); ++i) header += (i ? "," : "") + columns_[i].name;
  header += '\n';
  writeAll(header.data(), header.size());
}

CsvRecorder::~CsvRecorder() {
  if (fd_ < 0) return;
  try {
    drain();
  } catch (const std::exception&) {
    // A destructor cannot report; flush() reports the same failure to a caller that asks.
  }
  ::close(fd_);
}

void CsvRecorder::append() {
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
  if ((rows_ + 1) % flush_rows_ == 0)
    flush();
  else if (used_ >= kBlockBytes)
    drain();
}

void CsvRecorder::writeAll(const char* data, std::size_t size) {
  // One write() per block of whole rows: the kernel completes a write to a regular file
  // even when the process is killed, so the file ends on a whole row whatever happens.
  while (size > 0) {
    const ssize_t n = ::write(fd_, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

void CsvRecorder::drain() {
  if (used_ > 0) writeAll(buffer_.data(), used_);
  used_ = 0;
}

void CsvRecorder::flush() {
  drain();
}

}  // namespace shearer
