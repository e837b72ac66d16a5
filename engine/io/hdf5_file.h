#pragma once
// A small RAII wrapper over the HDF5 C API: the engine's one HDF5 writer and reader.
// Datasets are addressed by slash paths; missing groups are created on write.
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace shearlab::engine::io {

class Hdf5File {
 public:
  enum class Mode { create, read, append };
  Hdf5File(const std::string& path, Mode mode);
  ~Hdf5File();
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;
  Hdf5File(Hdf5File&& o) noexcept;
  Hdf5File& operator=(Hdf5File&& o) = delete;

  // dims: the dataset shape (its product must equal the element count); {} = 1-D.
  void write(const std::string& path, const double* data, std::size_t count, std::vector<std::size_t> dims = {});
  template <class A>
  void write(const std::string& path, const std::vector<double, A>& v, std::vector<std::size_t> dims = {}) {
    write(path, v.data(), v.size(), std::move(dims));
  }
  void write(const std::string& path, const std::int64_t* data, std::size_t count, std::vector<std::size_t> dims = {});
  void write(const std::string& path, const std::uint32_t* data, std::size_t count, std::vector<std::size_t> dims = {});
  void write(const std::string& path, const std::int8_t* data, std::size_t count, std::vector<std::size_t> dims = {});
  void write(const std::string& path, const std::uint8_t* data, std::size_t count, std::vector<std::size_t> dims = {});

  // Into a vector with another allocator (the engine's large arrays: engine/huge_pages.h).
  template <class T, class A>
    requires(!std::is_same_v<A, std::allocator<T>>)
  void read(const std::string& path, std::vector<T, A>& out) const {
    std::vector<T> raw;
    read(path, raw);
    out.assign(raw.begin(), raw.end());
  }
  void read(const std::string& path, std::vector<double>& out) const;
  void read(const std::string& path, std::vector<std::int64_t>& out) const;
  void read(const std::string& path, std::vector<std::uint32_t>& out) const;
  void read(const std::string& path, std::vector<std::int8_t>& out) const;
  void read(const std::string& path, std::vector<std::uint8_t>& out) const;
  bool exists(const std::string& path) const;

  // Attributes on a group or dataset (created if it is a missing group).
  void set_attribute(const std::string& object, const std::string& name, double value);
  void set_attribute(const std::string& object, const std::string& name, std::int64_t value);
  void set_attribute(const std::string& object, const std::string& name, const std::string& value);
  double attribute_double(const std::string& object, const std::string& name) const;
  std::int64_t attribute_int(const std::string& object, const std::string& name) const;
  std::string attribute_string(const std::string& object, const std::string& name) const;

  void ensure_group(const std::string& path);
  const std::string& path() const { return path_; }

 private:
  void write_raw(const std::string& path, std::int64_t type, const void* data, std::size_t count,
                 std::vector<std::size_t> dims);
  std::size_t read_raw(const std::string& path, std::int64_t type, void* data, std::size_t capacity,
                       bool size_only) const;
  template <class T>
  void read_vector(const std::string& path, std::int64_t type, std::vector<T>& out) const;
  std::int64_t open_object(const std::string& object) const;

  std::string path_;
  std::int64_t file_ = -1;
};

}  // namespace shearlab::engine::io
