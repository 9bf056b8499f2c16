#include "common/hdf5.hpp"

#include <fstream>

#include "common/error.hpp"
#include "common/input_path.hpp"

namespace grainbridge::h5 {

namespace {
// HDF5 prints its own error stack by default; we report errors ourselves.
struct SilenceHdf5 {
  SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const SilenceHdf5 silence_hdf5;

std::string join(const std::string& path, const std::string& name) {
  if (path.empty() || path == "/") return "/" + name;
  return path + "/" + name;
}
}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = H5I_INVALID_HID;
  }
  return *this;
}

void Handle::reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = H5I_INVALID_HID;
}

void Location::fail(const std::string& what) const { throw InputError(file_ + ": " + path_ + ": " + what); }

bool Location::exists(const std::string& name) const {
  // H5Lexists needs every intermediate link to exist, so test the path one segment at a time.
  std::size_t start = name.starts_with('/') ? 1 : 0;
  if (start == name.size()) return true;
  while (true) {
    const std::size_t slash = name.find('/', start);
    if (H5Lexists(id(), name.substr(0, slash).c_str(), H5P_DEFAULT) <= 0) return false;
    if (slash == std::string::npos) return true;
    start = slash + 1;
  }
}

Location Location::group(const std::string& name) const {
  hid_t g = exists(name) ? H5Gopen2(id(), name.c_str(), H5P_DEFAULT) : H5I_INVALID_HID;
  if (g < 0) fail("no group '" + name + "'");
  return Location(Handle(g, H5Gclose), file_, join(path_, name));
}

Location Location::create_group(const std::string& name) const {
  Handle plist(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(plist.id(), 1);
  hid_t g = H5Gcreate2(id(), name.c_str(), plist.id(), H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) fail("cannot create group '" + name + "'");
  return Location(Handle(g, H5Gclose), file_, join(path_, name));
}

Location Location::require_group(const std::string& name) const {
  return exists(name) ? group(name) : create_group(name);
}

Handle Location::open_dataset(const std::string& name) const {
  hid_t d = exists(name) ? H5Dopen2(id(), name.c_str(), H5P_DEFAULT) : H5I_INVALID_HID;
  if (d < 0) fail("no dataset '" + name + "'");
  return Handle(d, H5Dclose);
}

Dims Location::shape(const std::string& name) const {
  Handle d = open_dataset(name);
  Handle space(H5Dget_space(d.id()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0) fail("cannot read the shape of '" + name + "'");
  Dims dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
  return dims;
}

template <class T>
void Location::write(const std::string& name, const T* data, const Dims& dims, bool compress) const {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  hsize_t total = 1;
  for (hsize_t d : dims) total *= d;
  if (compress && total > 0) {
    H5Pset_chunk(plist.id(), static_cast<int>(dims.size()), dims.data());
    H5Pset_deflate(plist.id(), 4);
  }
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.id(), 1);
  Handle d(H5Dcreate2(id(), name.c_str(), native_type<T>(), space.id(), lcpl.id(), plist.id(), H5P_DEFAULT),
           H5Dclose);
  if (!d.valid()) fail("cannot create dataset '" + name + "'");
  if (total > 0 && H5Dwrite(d.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail("cannot write dataset '" + name + "'");
}

template <class T>
Array<T> Location::read(const std::string& name) const {
  Array<T> out;
  out.dims = shape(name);
  hsize_t total = 1;
  for (hsize_t d : out.dims) total *= d;
  out.data.resize(total);
  Handle d = open_dataset(name);
  if (total > 0 && H5Dread(d.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data.data()) < 0)
    fail("cannot read dataset '" + name + "' (truncated or wrong type?)");
  return out;
}

template <class T>
void Location::create_extendible(const std::string& name, const Dims& inner, hsize_t chunk_rows) const {
  Dims dims{0}, max_dims{H5S_UNLIMITED}, chunk{std::max<hsize_t>(chunk_rows, 1)};
  for (hsize_t n : inner) {
    dims.push_back(n);
    max_dims.push_back(n);
    chunk.push_back(std::max<hsize_t>(n, 1));
  }
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()), H5Sclose);
  Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_chunk(plist.id(), static_cast<int>(chunk.size()), chunk.data());
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.id(), 1);
  Handle d(H5Dcreate2(id(), name.c_str(), native_type<T>(), space.id(), lcpl.id(), plist.id(), H5P_DEFAULT),
           H5Dclose);
  if (!d.valid()) fail("cannot create dataset '" + name + "'");
}

void Location::resize_rows(const std::string& name, hsize_t rows) const {
  Dims dims = shape(name);
  dims[0] = rows;
  Handle d = open_dataset(name);
  if (H5Dset_extent(d.id(), dims.data()) < 0) fail("cannot resize dataset '" + name + "'");
}

template <class T>
void Location::append(const std::string& name, const T* data, hsize_t rows) const {
  Dims dims = shape(name);
  const hsize_t first = dims[0];
  dims[0] = first + rows;
  Handle d = open_dataset(name);
  if (H5Dset_extent(d.id(), dims.data()) < 0) fail("cannot extend dataset '" + name + "'");
  Handle file_space(H5Dget_space(d.id()), H5Sclose);
  Dims start(dims.size(), 0), count = dims;
  start[0] = first;
  count[0] = rows;
  H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle mem_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
  if (rows > 0 && H5Dwrite(d.id(), native_type<T>(), mem_space.id(), file_space.id(), H5P_DEFAULT, data) < 0)
    fail("cannot append to dataset '" + name + "'");
}

template <class T>
Array<T> Location::read_rows(const std::string& name, hsize_t first, hsize_t count) const {
  Array<T> out;
  out.dims = shape(name);
  if (out.dims.empty() || first + count > out.dims[0]) fail("rows out of range in '" + name + "'");
  out.dims[0] = count;
  hsize_t total = 1;
  for (hsize_t d : out.dims) total *= d;
  out.data.resize(total);
  Handle d = open_dataset(name);
  Handle file_space(H5Dget_space(d.id()), H5Sclose);
  Dims start(out.dims.size(), 0);
  start[0] = first;
  H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start.data(), nullptr, out.dims.data(), nullptr);
  Handle mem_space(H5Screate_simple(static_cast<int>(out.dims.size()), out.dims.data(), nullptr), H5Sclose);
  if (total > 0 &&
      H5Dread(d.id(), native_type<T>(), mem_space.id(), file_space.id(), H5P_DEFAULT, out.data.data()) < 0)
    fail("cannot read dataset '" + name + "' (truncated or wrong type?)");
  return out;
}

#define GRAINBRIDGE_H5_INSTANTIATE(T)                                                           \
  template void Location::write<T>(const std::string&, const T*, const Dims&, bool) const;      \
  template Array<T> Location::read<T>(const std::string&) const;                                \
  template void Location::create_extendible<T>(const std::string&, const Dims&, hsize_t) const; \
  template void Location::append<T>(const std::string&, const T*, hsize_t) const;               \
  template Array<T> Location::read_rows<T>(const std::string&, hsize_t, hsize_t) const;
GRAINBRIDGE_H5_INSTANTIATE(double)
GRAINBRIDGE_H5_INSTANTIATE(float)
GRAINBRIDGE_H5_INSTANTIATE(std::int64_t)
GRAINBRIDGE_H5_INSTANTIATE(std::int32_t)
GRAINBRIDGE_H5_INSTANTIATE(std::uint8_t)
GRAINBRIDGE_H5_INSTANTIATE(std::uint64_t)
#undef GRAINBRIDGE_H5_INSTANTIATE

namespace {
Handle create_attribute(hid_t loc, const std::string& name, hid_t type, hid_t space) {
  if (H5Aexists(loc, name.c_str()) > 0) H5Adelete(loc, name.c_str());
  return Handle(H5Acreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
}
}  // namespace

void Location::set_attribute(const std::string& name, const std::string& value) const {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id(), std::max<std::size_t>(value.size(), 1));
  H5Tset_cset(type.id(), H5T_CSET_UTF8);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a = create_attribute(id(), name, type.id(), space.id());
  if (!a.valid() || H5Awrite(a.id(), type.id(), value.empty() ? "" : value.data()) < 0)
    fail("cannot write attribute '" + name + "'");
}

void Location::set_attribute(const std::string& name, double value) const {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a = create_attribute(id(), name, H5T_NATIVE_DOUBLE, space.id());
  if (!a.valid() || H5Awrite(a.id(), H5T_NATIVE_DOUBLE, &value) < 0)
    fail("cannot write attribute '" + name + "'");
}

void Location::set_attribute(const std::string& name, std::int64_t value) const {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a = create_attribute(id(), name, H5T_NATIVE_INT64, space.id());
  if (!a.valid() || H5Awrite(a.id(), H5T_NATIVE_INT64, &value) < 0)
    fail("cannot write attribute '" + name + "'");
}

bool Location::has_attribute(const std::string& name) const { return H5Aexists(id(), name.c_str()) > 0; }

std::string Location::string_attribute(const std::string& name) const {
  Handle a(has_attribute(name) ? H5Aopen(id(), name.c_str(), H5P_DEFAULT) : H5I_INVALID_HID, H5Aclose);
  if (!a.valid()) fail("no attribute '" + name + "'");
  Handle type(H5Aget_type(a.id()), H5Tclose);
  if (H5Tget_class(type.id()) != H5T_STRING) fail("attribute '" + name + "' is not a string");
  std::string out;
  if (H5Tis_variable_str(type.id()) > 0) {
    char* s = nullptr;
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.id(), H5T_VARIABLE);
    if (H5Aread(a.id(), mem.id(), &s) < 0) fail("cannot read attribute '" + name + "'");
    out = s ? s : "";
    H5free_memory(s);
  } else {
    out.resize(H5Tget_size(type.id()));
    if (H5Aread(a.id(), type.id(), out.data()) < 0) fail("cannot read attribute '" + name + "'");
    while (!out.empty() && out.back() == '\0') out.pop_back();
  }
  return out;
}

double Location::double_attribute(const std::string& name) const {
  Handle a(has_attribute(name) ? H5Aopen(id(), name.c_str(), H5P_DEFAULT) : H5I_INVALID_HID, H5Aclose);
  double v = 0;
  if (!a.valid() || H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v) < 0) fail("no numeric attribute '" + name + "'");
  return v;
}

std::int64_t Location::int_attribute(const std::string& name) const {
  Handle a(has_attribute(name) ? H5Aopen(id(), name.c_str(), H5P_DEFAULT) : H5I_INVALID_HID, H5Aclose);
  std::int64_t v = 0;
  if (!a.valid() || H5Aread(a.id(), H5T_NATIVE_INT64, &v) < 0) fail("no integer attribute '" + name + "'");
  return v;
}

std::vector<std::string> Location::children() const {
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
  };
  H5Literate(id(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names);
  return names;
}

bool is_hdf5(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in.gcount() == 8 && std::string(sig, 8) == "\x89HDF\r\n\x1a\n";
}

File File::create(const std::filesystem::path& path) {
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0)
    throw InputError(path.string() + ": cannot create the HDF5 file (directory missing or not writable?)");
  return File(Handle(f, H5Fclose), path.string(), "/");
}

File File::open(const std::filesystem::path& path, bool writable) {
  check_input_file(path, "an HDF5 file");
  if (!is_hdf5(path)) throw InputError(path.string() + ": not an HDF5 file");
  hid_t f = H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT);
  // A file a run writes in SWMR mode, or one whose writer was killed (which leaves it marked open
  // for writing), opens for reading in SWMR read mode.
  if (f < 0 && !writable) f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
  if (f < 0) throw InputError(path.string() + ": cannot open the HDF5 file (truncated or corrupt?)");
  return File(Handle(f, H5Fclose), path.string(), "/");
}

void File::flush() const { H5Fflush(id(), H5F_SCOPE_GLOBAL); }

}  // namespace grainbridge::h5
