#include "sim/hdf5_recorder.h"

#include <hdf5.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace shearer {
namespace {

static_assert(std::is_same_v<hid_t, std::int64_t>, "the header keeps hid_t as std::int64_t");
static_assert(std::is_same_v<hsize_t, unsigned long long>, "written_ is an hsize_t");

/// An HDF5 identifier closed by its close function when it goes out of scope.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

/// Throws "cannot write PATH: WHAT" when an HDF5 call failed (a negative result).
void check(long long result, const std::string& path, const std::string& what) {
  if (result < 0) throw std::runtime_error("cannot write " + path + ": HDF5 failed to " + what);
}

/// File access with the latest format: SWMR needs it (HDF5 1.10, H5Fstart_swmr_write).
Handle latestFormatAccess(const std::string& path) {
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  check(fapl.get(), path, "create a file access list");
  check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), path,
        "select the latest file format");
  return fapl;
}

/// Writes the scalar UTF-8 string attribute `name` = `value` on object `obj`.
void writeStringAttribute(hid_t obj, const char* name, const std::string& value,
                          const std::string& path) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  check(type.get(), path, "copy the string type");
  check(H5Tset_size(type.get(), H5T_VARIABLE), path, "size the string type");
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), path, "set UTF-8");
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  check(space.get(), path, "create a scalar space");
  Handle attr(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  check(attr.get(), path, std::string("create the attribute ") + name);
  const char* text = value.c_str();
  check(H5Awrite(attr.get(), type.get(), &text), path, std::string("write the attribute ") + name);
}

}  // namespace

Hdf5Recorder::Hdf5Recorder(const std::string& path, std::vector<Column> columns, int flush_rows)
    : Recorder(path, std::move(columns)), buffer_(columns_.size()), flush_rows_(flush_rows) {
  if (columns_.empty()) throw std::invalid_argument(path + ": a recorder needs a column");
  const Handle fapl = latestFormatAccess(path);
  // The columns in the CSV's order: readers (h5py, pandas) iterate by creation order.
  Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  check(fcpl.get(), path, "create a file creation list");
  check(H5Pset_link_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), path,
        "track the order of the columns");
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get());
  check(file_, path, "create the file");
  try {
    const hsize_t empty = 0, unlimited = H5S_UNLIMITED;
    const hsize_t chunk = static_cast<hsize_t>(flush_rows_);
    // A value not yet written reads as NaN, never as a plausible 0.
    const double fill = std::numeric_limits<double>::quiet_NaN();
    Handle space(H5Screate_simple(1, &empty, &unlimited), H5Sclose);
    check(space.get(), path, "create a growing space");
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    check(dcpl.get(), path, "create a dataset property list");
    check(H5Pset_chunk(dcpl.get(), 1, &chunk), path, "set the chunk size");
    check(H5Pset_fill_value(dcpl.get(), H5T_NATIVE_DOUBLE, &fill), path, "set the fill value");
    // No creation times in the object headers: two equal runs write equal files.
    check(H5Pset_obj_track_times(dcpl.get(), false), path, "turn off the time stamps");
    // Every write is one whole chunk per column, written once: no chunk cache is needed.
    Handle dapl(H5Pcreate(H5P_DATASET_ACCESS), H5Pclose);
    check(dapl.get(), path, "create a dataset access list");
    check(H5Pset_chunk_cache(dapl.get(), 0, 0, 1.0), path, "turn off the chunk cache");
    for (const Column& c : columns_) {
      const hid_t d = H5Dcreate2(file_, c.name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                                 dcpl.get(), dapl.get());
      check(d, path, "create the dataset " + c.name);
      datasets_.push_back(d);
      writeStringAttribute(d, "unit", columnUnit(c.name), path);
    }
    for (auto& b : buffer_) b.reserve(chunk);
    check(H5Fstart_swmr_write(file_), path, "start SWMR writing");
  } catch (...) {
    close();
    throw;
  }
}

Hdf5Recorder::~Hdf5Recorder() {
  try {
    flush();
  } catch (const std::exception&) {
    // A destructor cannot report; flush() reports the same failure to a caller that asks.
  }
  close();
}

void Hdf5Recorder::close() {
  for (hid_t d : datasets_) H5Dclose(d);
  datasets_.clear();
  if (file_ >= 0) H5Fclose(file_);
  file_ = -1;
}

void Hdf5Recorder::append() {
  for (std::size_t i = 0; i < row_.size(); ++i) buffer_[i].push_back(row_[i]);
  if ((rows_ + 1) % flush_rows_ == 0) flush();
}

void Hdf5Recorder::flush() {
  if (file_ < 0 || buffer_.front().empty()) return;
  const hsize_t n = buffer_.front().size(), total = written_ + n;
  Handle memory(H5Screate_simple(1, &n, nullptr), H5Sclose);
  check(memory.get(), path_, "create a memory space");
  // The first column (time) last: its length is the number of whole rows on the file.
  for (std::size_t k = 1; k <= datasets_.size(); ++k) {
    const std::size_t i = k % datasets_.size();
    const hid_t d = datasets_[i];
    const std::string& name = columns_[i].name;
    check(H5Dset_extent(d, &total), path_, "extend " + name);
    Handle space(H5Dget_space(d), H5Sclose);
    check(space.get(), path_, "get the space of " + name);
    check(H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, &written_, nullptr, &n, nullptr), path_,
          "select the new rows of " + name);
    check(H5Dwrite(d, H5T_NATIVE_DOUBLE, memory.get(), space.get(), H5P_DEFAULT, buffer_[i].data()),
          path_, "write " + name);
    check(H5Dflush(d), path_, "flush " + name);
    buffer_[i].clear();
  }
  written_ = total;
}

void attachSummary(const std::string& path, const std::string& summary_json) {
  const Handle fapl = latestFormatAccess(path);
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get()), H5Fclose);
  check(file.get(), path, "open the file to attach the summary");
  const htri_t there = H5Aexists(file.get(), "summary");
  check(there, path, "look for the summary attribute");
  if (there > 0) check(H5Adelete(file.get(), "summary"), path, "remove the earlier summary");
  writeStringAttribute(file.get(), "summary", summary_json, path);
}

}  // namespace shearer
