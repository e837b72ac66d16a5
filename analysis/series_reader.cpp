#include "analysis/series_reader.h"

#include <H5Cpp.h>

#include <algorithm>

#include "core/errors.h"

namespace shearlab::analysis {

namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& object,
                       const std::string& what) {
  throw RuntimeError(file.string() + ": " + object + ": " + what);
}

H5::H5File open(const std::filesystem::path& file) {
  H5::Exception::dontPrint();
  if (!std::filesystem::exists(file)) fail(file, "/", "file does not exist");
  try {
    return H5::H5File(file.string(), H5F_ACC_RDONLY);
  } catch (const H5::Exception& e) {
    fail(file, "/", "cannot open as HDF5 (" + e.getDetailMsg() + ")");
  }
}

template <typename T>
std::vector<T> read_dataset(const H5::Group& g, const std::string& name, const H5::PredType& type) {
  H5::DataSet ds = g.openDataSet(name);
  const auto n = static_cast<size_t>(ds.getSpace().getSimpleExtentNpoints());
  std::vector<T> v(n);
  if (n > 0) ds.read(v.data(), type);
  return v;
}

bool has_link(const H5::Group& g, const std::string& name) {
  return H5Lexists(g.getId(), name.c_str(), H5P_DEFAULT) > 0;
}

std::vector<double> optional_doubles(const H5::Group& g, const std::string& name) {
  if (!has_link(g, name)) return {};
  return read_dataset<double>(g, name, H5::PredType::NATIVE_DOUBLE);
}

std::string string_attribute(const H5::H5Object& obj, const std::string& name) {
  if (!obj.attrExists(name)) return {};
  H5::Attribute a = obj.openAttribute(name);
  std::string s;
  a.read(a.getStrType(), s);
  // fixed-length strings may carry their NUL padding
  s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
  return s;
}

double double_attribute(const H5::H5Object& obj, const std::string& name) {
  if (!obj.attrExists(name)) return 0.0;
  double v = 0;
  obj.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &v);
  return v;
}

std::vector<std::string> children(const H5::Group& g) {
  std::vector<std::string> names;
  for (hsize_t i = 0; i < g.getNumObjs(); ++i) names.push_back(g.getObjnameByIdx(i));
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

std::span<const double> Series::operator[](const std::string& name) const {
  const auto it = columns.find(name);
  if (it == columns.end()) fail(file, "/series/" + name, "dataset missing");
  return it->second;
}

TestFileHeader read_test_header(const std::filesystem::path& h5) {
  H5::H5File f = open(h5);
  try {
    const H5::Group root = f.openGroup("/");
    return {string_attribute(root, "test_id"), string_attribute(root, "protocol"),
            string_attribute(root, "engine_version"), string_attribute(root, "spec")};
  } catch (const H5::Exception& e) {
    fail(h5, "/ attributes", e.getDetailMsg());
  }
}

Series read_series(const std::filesystem::path& h5) {
  H5::H5File f = open(h5);
  Series s;
  s.file = h5;
  if (!has_link(f, "series")) fail(h5, "/series", "group missing");
  try {
    const H5::Group g = f.openGroup("series");
    bool first = true;
    for (const auto& name : children(g)) {
      if (g.childObjType(name) != H5O_TYPE_DATASET) continue;
      auto v = read_dataset<double>(g, name, H5::PredType::NATIVE_DOUBLE);
      if (name == "stress_tensor_kPa") {
        s.stress_tensor_kPa = std::move(v);
        continue;
      }
      if (first) s.rows = v.size(), first = false;
      if (v.size() != s.rows) {
        fail(h5, "/series/" + name,
             "has " + std::to_string(v.size()) + " rows, other series have " +
                 std::to_string(s.rows));
      }
      s.columns.emplace(name, std::move(v));
    }
  } catch (const H5::Exception& e) {
    fail(h5, "/series", e.getDetailMsg());
  }
  if (!s.stress_tensor_kPa.empty() && s.stress_tensor_kPa.size() != 9 * s.rows)
    fail(h5, "/series/stress_tensor_kPa", "is not rows x 9");
  return s;
}

std::vector<SnapshotInfo> list_snapshots(const std::filesystem::path& h5) {
  H5::H5File f = open(h5);
  std::vector<SnapshotInfo> out;
  if (!has_link(f, "snapshots")) return out;
  try {
    const H5::Group g = f.openGroup("snapshots");
    for (const auto& name : children(g)) {
      if (g.childObjType(name) != H5O_TYPE_GROUP) continue;
      const H5::Group s = g.openGroup(name);
      out.push_back({name, double_attribute(s, "gamma"), double_attribute(s, "cycle"),
                     double_attribute(s, "time_s")});
    }
  } catch (const H5::Exception& e) {
    fail(h5, "/snapshots", e.getDetailMsg());
  }
  return out;
}

Snapshot read_snapshot(const std::filesystem::path& h5, const SnapshotInfo& which) {
  H5::H5File f = open(h5);
  const std::string path = "/snapshots/" + which.name;
  if (!has_link(f, "snapshots") || !has_link(f.openGroup("snapshots"), which.name))
    fail(h5, path, "group missing");
  Snapshot s;
  s.info = which;
  try {
    const H5::Group g = f.openGroup(path);
    if (has_link(g, "particles")) {
      const H5::Group p = g.openGroup("particles");
      s.position = optional_doubles(p, "position");
      s.radius = optional_doubles(p, "radius");
      s.rotation = optional_doubles(p, "rotation");
    }
    if (has_link(g, "contacts")) {
      const H5::Group c = g.openGroup("contacts");
      if (has_link(c, "pair"))
        s.pair = read_dataset<std::int64_t>(c, "pair", H5::PredType::NATIVE_INT64);
      s.force = optional_doubles(c, "force");
      s.branch = optional_doubles(c, "branch");
      s.sliding = optional_doubles(c, "sliding");
    }
    if (has_link(g, "top_wall")) {
      const H5::Group w = g.openGroup("top_wall");
      s.top_wall_x_mm = optional_doubles(w, "x_mm");
      s.top_wall_tau_kPa = optional_doubles(w, "tau_kPa");
      s.top_wall_sigma_z_kPa = optional_doubles(w, "sigma_z_kPa");
    }
  } catch (const H5::Exception& e) {
    fail(h5, path, e.getDetailMsg());
  }
  s.n_particles = s.radius.size();
  s.n_contacts = s.pair.size() / 2;
  if (s.position.size() != 3 * s.n_particles)
    fail(h5, path + "/particles/position", "is not n x 3");
  if (!s.rotation.empty() && s.rotation.size() != 3 * s.n_particles)
    fail(h5, path + "/particles/rotation", "is not n x 3");
  if (!s.force.empty() && s.force.size() != 3 * s.n_contacts)
    fail(h5, path + "/contacts/force", "is not m x 3");
  if (!s.sliding.empty() && s.sliding.size() != s.n_contacts)
    fail(h5, path + "/contacts/sliding", "is not m long");
  return s;
}

}  // namespace shearlab::analysis
