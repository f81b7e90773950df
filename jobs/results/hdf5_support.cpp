#include "jobs/results/hdf5_support.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace porodem::hdf5 {

namespace {

std::recursive_mutex& library_mutex() {
  static std::recursive_mutex m;
  return m;
}

thread_local int lock_depth = 0;

herr_t collect_message(unsigned /*n*/, const H5E_error2_t* err, void* out) {
  auto& text = *static_cast<std::string*>(out);
  if (err->desc != nullptr && err->desc[0] != '\0') {
    if (!text.empty()) text += "; ";
    text += err->desc;
  }
  return 0;
}

// Datasets smaller than this stay contiguous and uncompressed.
constexpr hsize_t kCompressFrom = 4096;
// Elements per chunk of a fixed-size array: 512 KiB of doubles.
constexpr hsize_t kChunkElements = 65536;
// gzip level 1: with the byte shuffle in front, higher levels gain a few percent on
// simulation doubles at several times the CPU cost.
constexpr unsigned kDeflateLevel = 1;

Handle make_string_type() {
  Handle t(check(H5Tcopy(H5T_C_S1), "copying the string type"), H5Tclose);
  check(H5Tset_size(t.get(), H5T_VARIABLE), "making a variable-length string type");
  check(H5Tset_cset(t.get(), H5T_CSET_UTF8), "setting UTF-8");
  return t;
}

Handle open_attribute(hid_t loc, const std::string& name) {
  return Handle(check(H5Aopen(loc, name.c_str(), H5P_DEFAULT),
                      ("opening attribute " + name).c_str()),
                H5Aclose);
}

Handle fresh_attribute(hid_t loc, const std::string& name, hid_t file_type) {
  if (check(H5Aexists(loc, name.c_str()), "checking an attribute") > 0)
    check(H5Adelete(loc, name.c_str()), ("replacing attribute " + name).c_str());
  Handle space(check(H5Screate(H5S_SCALAR), "creating a scalar space"), H5Sclose);
  return Handle(check(H5Acreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                 H5P_DEFAULT),
                      ("creating attribute " + name).c_str()),
                H5Aclose);
}

// Reads a string stored either variable-length (ours) or fixed-length (other tools).
std::string read_string(hid_t obj, hid_t file_type, bool attribute) {
  const auto read = [&](hid_t mem, void* buf) {
    return attribute ? H5Aread(obj, mem, buf)
                     : H5Dread(obj, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
  };
  if (H5Tget_class(file_type) != H5T_STRING) throw Error("expected a string");
  if (check(H5Tis_variable_str(file_type), "inspecting a string type") > 0) {
    Handle mem = make_string_type();
    char* p = nullptr;
    check(read(mem.get(), &p), "reading a string");
    std::string s = p != nullptr ? std::string(p) : std::string();
    H5free_memory(p);
    return s;
  }
  const size_t size = H5Tget_size(file_type);
  Handle mem(check(H5Tcopy(H5T_C_S1), "copying the string type"), H5Tclose);
  check(H5Tset_size(mem.get(), size + 1), "sizing a string type");
  std::string s(size + 1, '\0');
  check(read(mem.get(), s.data()), "reading a string");
  s.resize(std::strlen(s.c_str()));
  return s;
}

void sync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw std::runtime_error("cannot sync " + path + ": " + std::strerror(errno));
}

}  // namespace

Lock::Lock() : lock_(library_mutex()) {
  // A file whose close failed (disk full) stays open inside libhdf5; its exit-time cleanup
  // would then flush into a file that is gone and crash the process on the way out.
  // Before the first call into the library (every call is under this lock).
  static const bool no_atexit = (H5dont_atexit(), true);
  (void)no_atexit;
  if (lock_depth++ == 0 && H5Eget_auto2(H5E_DEFAULT, &saved_func_, &saved_data_) >= 0) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    restore_ = true;
  }
}

Lock::~Lock() {
  --lock_depth;
  if (restore_) H5Eset_auto2(H5E_DEFAULT, saved_func_, saved_data_);
}

Error::Error(const std::string& context)
    : std::runtime_error([&] {
        std::string text;
        H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_message, &text);
        H5Eclear2(H5E_DEFAULT);
        return text.empty() ? "HDF5: " + context : "HDF5: " + context + " (" + text + ")";
      }()) {}

hid_t check(hid_t id, const char* context) {
  if (id < 0) throw Error(context);
  return id;
}

Handle create_group(hid_t parent, const std::string& name) {
  return Handle(check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      ("creating group " + name).c_str()),
                H5Gclose);
}

Handle open_group(hid_t parent, const std::string& name) {
  return Handle(check(H5Gopen2(parent, name.c_str(), H5P_DEFAULT),
                      ("opening group " + name).c_str()),
                H5Gclose);
}

bool exists(hid_t loc, const std::string& path) {
  // H5Lexists needs every intermediate link to exist, so walk the path one link at a time.
  std::string prefix;
  size_t start = 0;
  while (start <= path.size()) {
    const size_t slash = path.find('/', start);
    const std::string part = path.substr(start, slash == std::string::npos ? std::string::npos
                                                                            : slash - start);
    if (!part.empty()) {
      prefix += prefix.empty() ? part : "/" + part;
      if (H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
      if (H5Oexists_by_name(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return !prefix.empty();
}

std::vector<std::string> list_group(hid_t group) {
  std::vector<std::string> names;
  H5G_info_t info;
  check(H5Gget_info(group, &info), "reading a group");
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t n = H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0,
                                         H5P_DEFAULT);
    if (n < 0) throw Error("listing a group");
    std::string name(static_cast<size_t>(n) + 1, '\0');
    H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                       H5P_DEFAULT);
    name.resize(static_cast<size_t>(n));
    names.push_back(std::move(name));
  }
  return names;
}

void write_attribute(hid_t loc, const std::string& name, double value) {
  Handle a = fresh_attribute(loc, name, H5T_IEEE_F64LE);
  check(H5Awrite(a.get(), H5T_NATIVE_DOUBLE, &value), ("writing attribute " + name).c_str());
}

void write_attribute(hid_t loc, const std::string& name, std::int64_t value) {
  Handle a = fresh_attribute(loc, name, H5T_STD_I64LE);
  check(H5Awrite(a.get(), H5T_NATIVE_INT64, &value), ("writing attribute " + name).c_str());
}

void write_attribute(hid_t loc, const std::string& name, const std::string& value) {
  Handle type = make_string_type();
  Handle a = fresh_attribute(loc, name, type.get());
  const char* p = value.c_str();
  check(H5Awrite(a.get(), type.get(), &p), ("writing attribute " + name).c_str());
}

bool has_attribute(hid_t loc, const std::string& name) {
  return check(H5Aexists(loc, name.c_str()), "checking an attribute") > 0;
}

double read_attribute_double(hid_t loc, const std::string& name) {
  Handle a = open_attribute(loc, name);
  double v = 0;
  check(H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v), ("reading attribute " + name).c_str());
  return v;
}

std::int64_t read_attribute_int(hid_t loc, const std::string& name) {
  Handle a = open_attribute(loc, name);
  std::int64_t v = 0;
  check(H5Aread(a.get(), H5T_NATIVE_INT64, &v), ("reading attribute " + name).c_str());
  return v;
}

std::string read_attribute_string(hid_t loc, const std::string& name) {
  Handle a = open_attribute(loc, name);
  Handle type(check(H5Aget_type(a.get()), "reading an attribute type"), H5Tclose);
  return read_string(a.get(), type.get(), true);
}

void write_string_dataset(hid_t loc, const std::string& name, const std::string& value) {
  Handle type = make_string_type();
  Handle space(check(H5Screate(H5S_SCALAR), "creating a scalar space"), H5Sclose);
  Handle d(check(H5Dcreate2(loc, name.c_str(), type.get(), space.get(), H5P_DEFAULT,
                            H5P_DEFAULT, H5P_DEFAULT),
                 ("creating dataset " + name).c_str()),
           H5Dclose);
  const char* p = value.c_str();
  check(H5Dwrite(d.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p),
        ("writing dataset " + name).c_str());
}

std::string read_string_dataset(hid_t loc, const std::string& name) {
  Handle d(check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), ("opening dataset " + name).c_str()),
           H5Dclose);
  Handle type(check(H5Dget_type(d.get()), "reading a dataset type"), H5Tclose);
  return read_string(d.get(), type.get(), false);
}

void write_array(hid_t loc, const std::string& name, hid_t mem_type, const void* data,
                 hsize_t rows, hsize_t cols) {
  const hsize_t dims[2] = {rows, cols};
  const int rank = cols == 1 ? 1 : 2;
  Handle space(check(H5Screate_simple(rank, dims, nullptr), "creating a dataspace"), H5Sclose);
  Handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "creating dataset properties"), H5Pclose);
  if (rows * cols >= kCompressFrom) {
    const hsize_t chunk_rows = std::max<hsize_t>(1, std::min(rows, kChunkElements / cols));
    const hsize_t chunk[2] = {chunk_rows, cols};
    check(H5Pset_chunk(dcpl.get(), rank, chunk), "setting the chunk size");
    check(H5Pset_shuffle(dcpl.get()), "setting the shuffle filter");
    check(H5Pset_deflate(dcpl.get(), kDeflateLevel), "setting gzip");
  }
  // Little-endian file types of the memory type's class and size, so files read the same
  // on any machine.
  Handle file_type(check(H5Tcopy(mem_type), "copying a type"), H5Tclose);
  check(H5Tset_order(file_type.get(), H5T_ORDER_LE), "setting byte order");
  Handle d(check(H5Dcreate2(loc, name.c_str(), file_type.get(), space.get(), H5P_DEFAULT,
                            dcpl.get(), H5P_DEFAULT),
                 ("creating dataset " + name).c_str()),
           H5Dclose);
  if (rows * cols > 0)
    check(H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          ("writing dataset " + name).c_str());
}

std::pair<hsize_t, hsize_t> dataset_shape(hid_t loc, const std::string& name) {
  Handle d(check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), ("opening dataset " + name).c_str()),
           H5Dclose);
  Handle space(check(H5Dget_space(d.get()), "reading a dataspace"), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0 || rank > 2) throw Error("dataset " + name + " is not 1-D or 2-D");
  hsize_t dims[2] = {1, 1};
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  return {dims[0], rank == 2 ? dims[1] : 1};
}

void read_array(hid_t loc, const std::string& name, hid_t mem_type, void* data,
                hsize_t elements) {
  if (elements == 0) return;
  Handle d(check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), ("opening dataset " + name).c_str()),
           H5Dclose);
  Handle space(check(H5Dget_space(d.get()), "reading a dataspace"), H5Sclose);
  if (static_cast<hsize_t>(H5Sget_simple_extent_npoints(space.get())) != elements)
    throw Error("dataset " + name + " has an unexpected size");
  check(H5Dread(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
        ("reading dataset " + name).c_str());
}

AppendableColumn::AppendableColumn(hid_t loc, const std::string& name, hid_t file_type,
                                   hid_t mem_type, hsize_t chunk_rows)
    : mem_type_(mem_type) {
  const hsize_t dims[1] = {0};
  const hsize_t maxdims[1] = {H5S_UNLIMITED};
  Handle space(check(H5Screate_simple(1, dims, maxdims), "creating a dataspace"), H5Sclose);
  Handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "creating dataset properties"), H5Pclose);
  const hsize_t chunk[1] = {chunk_rows};
  check(H5Pset_chunk(dcpl.get(), 1, chunk), "setting the chunk size");
  check(H5Pset_shuffle(dcpl.get()), "setting the shuffle filter");
  check(H5Pset_deflate(dcpl.get(), kDeflateLevel), "setting gzip");
  dataset_ = Handle(check(H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                     dcpl.get(), H5P_DEFAULT),
                          ("creating dataset " + name).c_str()),
                    H5Dclose);
}

void AppendableColumn::append(const void* data, hsize_t count) {
  if (count == 0) return;
  const hsize_t new_size[1] = {size_ + count};
  check(H5Dset_extent(dataset_.get(), new_size), "extending a dataset");
  Handle file_space(check(H5Dget_space(dataset_.get()), "reading a dataspace"), H5Sclose);
  const hsize_t start[1] = {size_};
  const hsize_t n[1] = {count};
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, n, nullptr),
        "selecting rows");
  Handle mem_space(check(H5Screate_simple(1, n, nullptr), "creating a dataspace"), H5Sclose);
  check(H5Dwrite(dataset_.get(), mem_type_, mem_space.get(), file_space.get(), H5P_DEFAULT,
                 data),
        "appending rows");
  size_ += count;
}

void durable_rename(const std::string& from, const std::string& to) {
  sync_path(from, O_RDONLY);
  if (std::rename(from.c_str(), to.c_str()) != 0)
    throw std::runtime_error("cannot rename " + from + " to " + to + ": " +
                             std::strerror(errno));
  const std::filesystem::path parent = std::filesystem::path(to).parent_path();
  sync_path(parent.empty() ? std::filesystem::path(".").string() : parent.string(),
            O_RDONLY | O_DIRECTORY);
}

}  // namespace porodem::hdf5
