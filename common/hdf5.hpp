#pragma once
// A small RAII layer over the HDF5 C API: files, groups, datasets (fixed and extendible along
// the first axis) and attributes. Every failure becomes an InputError naming the file and object,
// so a truncated or foreign file gives a message, never a crash.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace grainbridge::h5 {

// Owns one hid_t and closes it with the matching H5?close.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  void reset();
  hid_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

template <class T>
hid_t native_type();
template <>
inline hid_t native_type<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
inline hid_t native_type<float>() {
  return H5T_NATIVE_FLOAT;
}
template <>
inline hid_t native_type<std::int64_t>() {
  return H5T_NATIVE_INT64;
}
template <>
inline hid_t native_type<std::int32_t>() {
  return H5T_NATIVE_INT32;
}
template <>
inline hid_t native_type<std::uint8_t>() {
  return H5T_NATIVE_UINT8;
}
template <>
inline hid_t native_type<std::uint64_t>() {
  return H5T_NATIVE_UINT64;
}

using Dims = std::vector<hsize_t>;

template <class T>
struct Array {
  std::vector<T> data;  // row-major
  Dims dims;
};

// A group or a file: anything that holds named objects.
class Location {
 public:
  Location(Handle h, std::string file, std::string path)
      : h_(std::move(h)), file_(std::move(file)), path_(std::move(path)) {}
  hid_t id() const { return h_.id(); }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

  bool exists(const std::string& name) const;             // a relative path, intermediate groups checked
  Location group(const std::string& name) const;          // open, InputError if absent
  Location create_group(const std::string& name) const;   // creates missing parents
  Location require_group(const std::string& name) const;  // open or create

  template <class T>
  void write(const std::string& name, const T* data, const Dims& dims, bool compress = false) const;
  template <class T>
  void write(const std::string& name, const std::vector<T>& data) const {
    write(name, data.data(), Dims{data.size()});
  }
  template <class T>
  Array<T> read(const std::string& name) const;
  Dims shape(const std::string& name) const;

  // Extendible along axis 0 with `inner` trailing dimensions; appends one slab per call.
  template <class T>
  void create_extendible(const std::string& name, const Dims& inner, hsize_t chunk_rows) const;
  template <class T>
  void append(const std::string& name, const T* data, hsize_t rows) const;
  // Shrinks (or grows) axis 0 of an extendible dataset.
  void resize_rows(const std::string& name, hsize_t rows) const;
  // Reads rows [first, first + count) of a dataset along axis 0.
  template <class T>
  Array<T> read_rows(const std::string& name, hsize_t first, hsize_t count) const;

  void set_attribute(const std::string& name, const std::string& value) const;
  void set_attribute(const std::string& name, double value) const;
  void set_attribute(const std::string& name, std::int64_t value) const;
  bool has_attribute(const std::string& name) const;
  std::string string_attribute(const std::string& name) const;
  double double_attribute(const std::string& name) const;
  std::int64_t int_attribute(const std::string& name) const;

  std::vector<std::string> children() const;

  [[noreturn]] void fail(const std::string& what) const;

 private:
  Handle open_dataset(const std::string& name) const;
  Handle h_;
  std::string file_;
  std::string path_;
};

class File : public Location {
 public:
  static File create(const std::filesystem::path& path);  // truncates
  static File open(const std::filesystem::path& path, bool writable = false);
  void flush() const;

 private:
  using Location::Location;
};

// True if the file starts with the HDF5 signature (cheap check before opening).
bool is_hdf5(const std::filesystem::path& path);

}  // namespace grainbridge::h5
