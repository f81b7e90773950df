// Shared plumbing of the HDF5 result writer and reader (jobs/results/hdf5_result_writer,
// jobs/results/result_file): owned HDF5 handles, the process-wide HDF5 lock, errors that carry
// HDF5's own message, and typed read/write of attributes and 1-D/2-D datasets.
// Internal to jobs/; nothing above this layer includes it.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace porodem::hdf5 {

// HDF5 is one library-wide state machine; this lock serialises every call the project
// makes into it, so that worker threads writing results and API threads reading them never
// overlap, whether or not the installed libhdf5 was built thread-safe. While held, HDF5's
// automatic error printing is off: failures become exceptions carrying its message.
class Lock {
 public:
  Lock();
  ~Lock();
  Lock(const Lock&) = delete;
  Lock& operator=(const Lock&) = delete;

 private:
  std::unique_lock<std::recursive_mutex> lock_;
  H5E_auto2_t saved_func_ = nullptr;
  void* saved_data_ = nullptr;
  bool restore_ = false;
};

// An HDF5 call failed. what(): "<context>: <HDF5's innermost messages>".
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& context);
};

// Throws Error(context) when an HDF5 call returned a negative id or status.
hid_t check(hid_t id, const char* context);
inline herr_t check(herr_t status, const char* context) {
  if (status < 0) throw Error(context);
  return status;
}

// One owned HDF5 identifier, closed with the function matching its kind.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close_fn)(hid_t)) : id_(id), close_(close_fn) {}
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset() {
    if (id_ >= 0 && close_ != nullptr) close_(id_);
    id_ = H5I_INVALID_HID;
  }
  // Closes now and reports a failure (the destructor cannot).
  void close(const char* context) {
    if (id_ < 0) return;
    const hid_t id = id_;
    id_ = H5I_INVALID_HID;
    check(close_(id), context);
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

// The HDF5 memory type of a C++ element type.
template <typename T>
hid_t native_type() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, float>) return H5T_NATIVE_FLOAT;
  else if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
  else if constexpr (std::is_same_v<T, std::int32_t>) return H5T_NATIVE_INT32;
  else if constexpr (std::is_same_v<T, std::uint8_t>) return H5T_NATIVE_UINT8;
  else static_assert(sizeof(T) == 0, "no HDF5 type for this element type");
}

// Groups and links.
Handle create_group(hid_t parent, const std::string& name);
Handle open_group(hid_t parent, const std::string& name);
// True when `path` (relative to `loc`, '/'-separated) names an existing object.
bool exists(hid_t loc, const std::string& path);
// Names of the links directly in a group, in name order.
std::vector<std::string> list_group(hid_t group);

// Attributes (scalars). Strings are variable-length UTF-8, which h5py reads as str.
void write_attribute(hid_t loc, const std::string& name, double value);
void write_attribute(hid_t loc, const std::string& name, std::int64_t value);
void write_attribute(hid_t loc, const std::string& name, const std::string& value);
bool has_attribute(hid_t loc, const std::string& name);
double read_attribute_double(hid_t loc, const std::string& name);
std::int64_t read_attribute_int(hid_t loc, const std::string& name);
std::string read_attribute_string(hid_t loc, const std::string& name);

// A scalar variable-length UTF-8 string dataset (the stored JSON documents).
void write_string_dataset(hid_t loc, const std::string& name, const std::string& value);
std::string read_string_dataset(hid_t loc, const std::string& name);

// Fixed-size datasets of `rows` x `cols` elements (cols = 1: one dimension). Arrays past a
// few thousand elements are chunked and compressed (shuffle + gzip); small ones stay
// contiguous, where a chunk index would cost more than compression saves.
void write_array(hid_t loc, const std::string& name, hid_t mem_type, const void* data,
                 hsize_t rows, hsize_t cols);
template <typename T>
void write_array(hid_t loc, const std::string& name, const std::vector<T>& v) {
  write_array(loc, name, native_type<T>(), v.data(), v.size(), 1);
}

// Extent of a dataset (rank 1 or 2): {rows, cols}, cols = 1 for rank 1.
std::pair<hsize_t, hsize_t> dataset_shape(hid_t loc, const std::string& name);
// Whole dataset read, converted by HDF5 to T.
void read_array(hid_t loc, const std::string& name, hid_t mem_type, void* data,
                hsize_t elements);
template <typename T>
std::vector<T> read_array(hid_t loc, const std::string& name) {
  const auto [rows, cols] = dataset_shape(loc, name);
  std::vector<T> v(rows * cols);
  read_array(loc, name, native_type<T>(), v.data(), v.size());
  return v;
}

// A 1-D dataset that grows by appending (unlimited, chunked, compressed).
class AppendableColumn {
 public:
  AppendableColumn(hid_t loc, const std::string& name, hid_t file_type, hid_t mem_type,
                   hsize_t chunk_rows);
  // Appends `count` elements of the memory type.
  void append(const void* data, hsize_t count);
  hsize_t size() const { return size_; }
  void close() { dataset_.close("closing an appendable dataset"); }

 private:
  Handle dataset_;
  hid_t mem_type_;
  hsize_t size_ = 0;
};

// Renames `from` over `to` after forcing the data of `from` to disk, then syncs the folder,
// so that after a crash either the old `to` or the whole new one exists.
void durable_rename(const std::string& from, const std::string& to);

}  // namespace porodem::hdf5
