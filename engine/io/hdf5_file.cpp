#include "engine/io/hdf5_file.h"

#include <hdf5.h>

#include "core/errors.h"

namespace shearlab::engine::io {

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw RuntimeError("HDF5 " + file + ": " + what);
}

// Silences HDF5's own error printing once per process: we throw instead.
void quiet() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

}  // namespace

Hdf5File::Hdf5File(const std::string& path, Mode mode) : path_(path) {
  quiet();
  switch (mode) {
    case Mode::create: {
      // The 1.8 object headers store a large attribute densely: with the oldest format an
      // attribute is limited to 64 KiB, less than the spec of a scene with a few hundred
      // particles listed inline (readers from HDF5 1.8 on open the file).
      const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
      H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
      file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
      H5Pclose(fapl);
      break;
    }
    case Mode::read:
      file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      break;
    case Mode::append:
      file_ = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
      break;
  }
  if (file_ < 0) fail(path, mode == Mode::create ? "cannot create the file" : "cannot open the file");
}

Hdf5File::Hdf5File(Hdf5File&& o) noexcept : path_(std::move(o.path_)), file_(o.file_) { o.file_ = -1; }

Hdf5File::~Hdf5File() {
  if (file_ >= 0) H5Fclose(file_);
}

void Hdf5File::ensure_group(const std::string& path) {
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    pos = path.find('/', pos + 1);
    const std::string part = path.substr(0, pos);
    if (part.empty() || part == "/") continue;
    if (H5Lexists(file_, part.c_str(), H5P_DEFAULT) > 0) continue;
    const hid_t g = H5Gcreate2(file_, part.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) fail(path_, "cannot create group " + part);
    H5Gclose(g);
  }
}

bool Hdf5File::exists(const std::string& path) const {
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    pos = path.find('/', pos + 1);
    const std::string part = path.substr(0, pos);
    if (part.empty() || part == "/") continue;
    if (H5Lexists(file_, part.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

void Hdf5File::write_raw(const std::string& path, std::int64_t type, const void* data, std::size_t count,
                         std::vector<std::size_t> dims) {
  if (dims.empty()) dims = {count};
  std::vector<hsize_t> h(dims.begin(), dims.end());
  std::size_t total = 1;
  for (auto d : dims) total *= d;
  if (total != count) fail(path_, "shape does not match the data for " + path);
  const auto slash = path.rfind('/');
  if (slash != std::string::npos && slash > 0) ensure_group(path.substr(0, slash));
  if (H5Lexists(file_, path.c_str(), H5P_DEFAULT) > 0) H5Ldelete(file_, path.c_str(), H5P_DEFAULT);
  const hid_t space = H5Screate_simple(static_cast<int>(h.size()), h.data(), nullptr);
  const hid_t set = H5Dcreate2(file_, path.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (set < 0) {
    H5Sclose(space);
    fail(path_, "cannot create dataset " + path);
  }
  herr_t st = 0;
  if (count > 0) st = H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Dclose(set);
  H5Sclose(space);
  if (st < 0) fail(path_, "cannot write dataset " + path);
}

void Hdf5File::write(const std::string& p, const double* d, std::size_t n, std::vector<std::size_t> dims) {
  write_raw(p, H5T_NATIVE_DOUBLE, d, n, std::move(dims));
}
void Hdf5File::write(const std::string& p, const std::int64_t* d, std::size_t n, std::vector<std::size_t> dims) {
  write_raw(p, H5T_NATIVE_INT64, d, n, std::move(dims));
}
void Hdf5File::write(const std::string& p, const std::uint32_t* d, std::size_t n, std::vector<std::size_t> dims) {
  write_raw(p, H5T_NATIVE_UINT32, d, n, std::move(dims));
}
void Hdf5File::write(const std::string& p, const std::int8_t* d, std::size_t n, std::vector<std::size_t> dims) {
  write_raw(p, H5T_NATIVE_INT8, d, n, std::move(dims));
}
void Hdf5File::write(const std::string& p, const std::uint8_t* d, std::size_t n, std::vector<std::size_t> dims) {
  write_raw(p, H5T_NATIVE_UINT8, d, n, std::move(dims));
}

std::size_t Hdf5File::read_raw(const std::string& path, std::int64_t type, void* data, std::size_t capacity,
                               bool size_only) const {
  const hid_t set = H5Dopen2(file_, path.c_str(), H5P_DEFAULT);
  if (set < 0) fail(path_, "missing dataset " + path);
  const hid_t space = H5Dget_space(set);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  H5Sclose(space);
  if (size_only) {
    H5Dclose(set);
    return static_cast<std::size_t>(n);
  }
  if (static_cast<std::size_t>(n) != capacity) {
    H5Dclose(set);
    fail(path_, "unexpected size of " + path);
  }
  herr_t st = 0;
  if (n > 0) st = H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Dclose(set);
  if (st < 0) fail(path_, "cannot read " + path);
  return static_cast<std::size_t>(n);
}

template <class T>
void Hdf5File::read_vector(const std::string& path, std::int64_t type, std::vector<T>& out) const {
  out.resize(read_raw(path, type, nullptr, 0, true));
  read_raw(path, type, out.data(), out.size(), false);
}

void Hdf5File::read(const std::string& p, std::vector<double>& o) const { read_vector(p, H5T_NATIVE_DOUBLE, o); }
void Hdf5File::read(const std::string& p, std::vector<std::int64_t>& o) const { read_vector(p, H5T_NATIVE_INT64, o); }
void Hdf5File::read(const std::string& p, std::vector<std::uint32_t>& o) const {
  read_vector(p, H5T_NATIVE_UINT32, o);
}
void Hdf5File::read(const std::string& p, std::vector<std::int8_t>& o) const { read_vector(p, H5T_NATIVE_INT8, o); }
void Hdf5File::read(const std::string& p, std::vector<std::uint8_t>& o) const { read_vector(p, H5T_NATIVE_UINT8, o); }

std::int64_t Hdf5File::open_object(const std::string& object) const {
  const hid_t o = H5Oopen(file_, object.c_str(), H5P_DEFAULT);
  if (o < 0) fail(path_, "missing object " + object);
  return o;
}

namespace {
void write_attribute(hid_t obj, const std::string& name, hid_t type, const void* value, const std::string& file) {
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t st = a >= 0 ? H5Awrite(a, type, value) : -1;
  if (a >= 0) H5Aclose(a);
  H5Sclose(space);
  if (st < 0) fail(file, "cannot write attribute " + name);
}
}  // namespace

void Hdf5File::set_attribute(const std::string& object, const std::string& name, double value) {
  if (object != "/") ensure_group(object);
  const hid_t o = open_object(object);
  write_attribute(o, name, H5T_NATIVE_DOUBLE, &value, path_);
  H5Oclose(o);
}

void Hdf5File::set_attribute(const std::string& object, const std::string& name, std::int64_t value) {
  if (object != "/") ensure_group(object);
  const hid_t o = open_object(object);
  write_attribute(o, name, H5T_NATIVE_INT64, &value, path_);
  H5Oclose(o);
}

void Hdf5File::set_attribute(const std::string& object, const std::string& name, const std::string& value) {
  if (object != "/") ensure_group(object);
  const hid_t o = open_object(object);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  write_attribute(o, name, type, value.c_str(), path_);
  H5Tclose(type);
  H5Oclose(o);
}

double Hdf5File::attribute_double(const std::string& object, const std::string& name) const {
  const hid_t o = open_object(object);
  const hid_t a = H5Aopen(o, name.c_str(), H5P_DEFAULT);
  double v = 0.0;
  const herr_t st = a >= 0 ? H5Aread(a, H5T_NATIVE_DOUBLE, &v) : -1;
  if (a >= 0) H5Aclose(a);
  H5Oclose(o);
  if (st < 0) fail(path_, "missing attribute " + object + "@" + name);
  return v;
}

std::int64_t Hdf5File::attribute_int(const std::string& object, const std::string& name) const {
  const hid_t o = open_object(object);
  const hid_t a = H5Aopen(o, name.c_str(), H5P_DEFAULT);
  std::int64_t v = 0;
  const herr_t st = a >= 0 ? H5Aread(a, H5T_NATIVE_INT64, &v) : -1;
  if (a >= 0) H5Aclose(a);
  H5Oclose(o);
  if (st < 0) fail(path_, "missing attribute " + object + "@" + name);
  return v;
}

std::string Hdf5File::attribute_string(const std::string& object, const std::string& name) const {
  const hid_t o = open_object(object);
  const hid_t a = H5Aopen(o, name.c_str(), H5P_DEFAULT);
  if (a < 0) {
    H5Oclose(o);
    fail(path_, "missing attribute " + object + "@" + name);
  }
  const hid_t ftype = H5Aget_type(a);
  const std::size_t size = H5Tget_size(ftype);
  std::string v(size, '\0');
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, size);
  const herr_t st = H5Aread(a, type, v.data());
  H5Tclose(type);
  H5Tclose(ftype);
  H5Aclose(a);
  H5Oclose(o);
  if (st < 0) fail(path_, "cannot read attribute " + object + "@" + name);
  v.resize(v.find('\0') == std::string::npos ? v.size() : v.find('\0'));
  return v;
}

}  // namespace shearlab::engine::io
