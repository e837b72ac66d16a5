#include "engine/io/test_output.h"

#include <cstdio>

#include "core/errors.h"

namespace shearlab::engine {

namespace h5 {

void write_doubles(H5::Group& g, const std::string& name, const std::vector<double>& v,
                   std::size_t columns) {
  const hsize_t rank = columns == 1 ? 1 : 2;
  const hsize_t dims[2] = {v.size() / columns, columns};
  H5::DataSpace space(static_cast<int>(rank), dims);
  auto ds = g.createDataSet(name, H5::PredType::NATIVE_DOUBLE, space);
  if (!v.empty()) ds.write(v.data(), H5::PredType::NATIVE_DOUBLE);
}

std::vector<double> read_doubles(const H5::Group& g, const std::string& name) {
  auto ds = g.openDataSet(name);
  std::vector<double> v(static_cast<std::size_t>(ds.getSpace().getSimpleExtentNpoints()));
  if (!v.empty()) ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
  return v;
}

void write_int64s(H5::Group& g, const std::string& name, const std::vector<std::int64_t>& v,
                  std::size_t columns) {
  const hsize_t rank = columns == 1 ? 1 : 2;
  const hsize_t dims[2] = {v.size() / columns, columns};
  H5::DataSpace space(static_cast<int>(rank), dims);
  auto ds = g.createDataSet(name, H5::PredType::NATIVE_INT64, space);
  if (!v.empty()) ds.write(v.data(), H5::PredType::NATIVE_INT64);
}

std::vector<std::int64_t> read_int64s(const H5::Group& g, const std::string& name) {
  auto ds = g.openDataSet(name);
  std::vector<std::int64_t> v(static_cast<std::size_t>(ds.getSpace().getSimpleExtentNpoints()));
  if (!v.empty()) ds.read(v.data(), H5::PredType::NATIVE_INT64);
  return v;
}

void write_attribute(H5::H5Object& o, const std::string& name, double value) {
  auto a = o.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR));
  a.write(H5::PredType::NATIVE_DOUBLE, &value);
}

void write_attribute(H5::H5Object& o, const std::string& name, const std::string& value) {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  auto a = o.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  a.write(type, value);
}

double read_double_attribute(const H5::H5Object& o, const std::string& name) {
  double v = 0;
  o.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &v);
  return v;
}

std::string read_string_attribute(const H5::H5Object& o, const std::string& name) {
  auto a = o.openAttribute(name);
  std::string v;
  a.read(a.getStrType(), v);
  return v;
}

}  // namespace h5

void write_series(H5::Group& group, const std::vector<SeriesRow>& rows) {
  std::vector<double> column(rows.size());
  for (std::size_t c = 0; c < series_columns.size(); ++c) {
    for (std::size_t i = 0; i < rows.size(); ++i) column[i] = rows[i].*series_columns[c];
    h5::write_doubles(group, series_column_names[c], column);
  }
  std::vector<double> tensor;
  tensor.reserve(rows.size() * 9);
  for (const auto& r : rows) tensor.insert(tensor.end(), r.stress_tensor_kPa.begin(), r.stress_tensor_kPa.end());
  h5::write_doubles(group, "stress_tensor_kPa", tensor, 9);
}

std::vector<SeriesRow> read_series(const H5::Group& group) {
  std::vector<SeriesRow> rows;
  for (std::size_t c = 0; c < series_columns.size(); ++c) {
    const auto column = h5::read_doubles(group, series_column_names[c]);
    if (c == 0) rows.resize(column.size());
    if (column.size() != rows.size()) throw RuntimeError("series columns of different lengths");
    for (std::size_t i = 0; i < rows.size(); ++i) rows[i].*series_columns[c] = column[i];
  }
  const auto tensor = h5::read_doubles(group, "stress_tensor_kPa");
  if (tensor.size() != rows.size() * 9) throw RuntimeError("stress_tensor_kPa has the wrong size");
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t k = 0; k < 9; ++k) rows[i].stress_tensor_kPa[k] = tensor[i * 9 + k];
  return rows;
}

void write_snapshot(H5::Group& group, const Snapshot& s) {
  h5::write_attribute(group, "gamma", s.gamma);
  h5::write_attribute(group, "cycle", s.cycle);
  h5::write_attribute(group, "time_s", s.time_s);
  auto p = group.createGroup("particles");
  h5::write_doubles(p, "position", s.position, 3);
  h5::write_doubles(p, "radius", s.radius);
  h5::write_doubles(p, "velocity", s.velocity, 3);
  h5::write_doubles(p, "rotation", s.rotation, 3);
  h5::write_doubles(p, "mu_r", s.mu_r);
  auto c = group.createGroup("contacts");
  h5::write_int64s(c, "pair", s.pair, 2);
  h5::write_doubles(c, "force", s.force, 3);
  h5::write_doubles(c, "branch", s.branch, 3);
  std::vector<double> sliding(s.sliding.begin(), s.sliding.end());
  h5::write_doubles(c, "sliding", sliding);
  auto w = group.createGroup("top_wall");
  h5::write_doubles(w, "x_mm", s.wall_x_mm);
  h5::write_doubles(w, "tau_kPa", s.wall_tau_kPa);
  h5::write_doubles(w, "sigma_z_kPa", s.wall_sigma_z_kPa);
}

Snapshot read_snapshot(const H5::Group& group) {
  Snapshot s;
  s.gamma = h5::read_double_attribute(group, "gamma");
  s.cycle = h5::read_double_attribute(group, "cycle");
  s.time_s = h5::read_double_attribute(group, "time_s");
  auto p = group.openGroup("particles");
  s.position = h5::read_doubles(p, "position");
  s.radius = h5::read_doubles(p, "radius");
  s.velocity = h5::read_doubles(p, "velocity");
  s.rotation = h5::read_doubles(p, "rotation");
  s.mu_r = h5::read_doubles(p, "mu_r");
  auto c = group.openGroup("contacts");
  s.pair = h5::read_int64s(c, "pair");
  s.force = h5::read_doubles(c, "force");
  s.branch = h5::read_doubles(c, "branch");
  for (double v : h5::read_doubles(c, "sliding")) s.sliding.push_back(static_cast<std::int8_t>(v));
  auto w = group.openGroup("top_wall");
  s.wall_x_mm = h5::read_doubles(w, "x_mm");
  s.wall_tau_kPa = h5::read_doubles(w, "tau_kPa");
  s.wall_sigma_z_kPa = h5::read_doubles(w, "sigma_z_kPa");
  return s;
}

std::string snapshot_name(std::size_t index) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%04zu", index);
  return buffer;
}

void write_test_file(const std::filesystem::path& path, const TestIdentity& identity,
                     const std::vector<SeriesRow>& rows, const std::vector<Snapshot>& snapshots) {
  const auto partial = std::filesystem::path(path.string() + ".partial");
  try {
    H5::H5File file(partial.string(), H5F_ACC_TRUNC);
    h5::write_attribute(file, "test_id", identity.test_id);
    h5::write_attribute(file, "protocol", identity.protocol);
    h5::write_attribute(file, "engine_version", identity.engine_version);
    h5::write_attribute(file, "build", identity.build);
    h5::write_attribute(file, "spec", identity.spec_json);
    auto series = file.createGroup("series");
    write_series(series, rows);
    auto group = file.createGroup("snapshots");
    for (std::size_t i = 0; i < snapshots.size(); ++i) {
      auto g = group.createGroup(snapshot_name(i));
      write_snapshot(g, snapshots[i]);
    }
  } catch (const H5::Exception& e) {
    throw RuntimeError("cannot write " + path.string() + ": " + e.getDetailMsg());
  }
  std::filesystem::rename(partial, path);
}

}  // namespace shearlab::engine
