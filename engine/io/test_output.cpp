#include "engine/io/test_output.h"

#include <cstdio>

#include "core/errors.h"

namespace shearlab::engine {

namespace {
std::vector<double> read_doubles(const io::Hdf5File& f, const std::string& path) {
  std::vector<double> v;
  f.read(path, v);
  return v;
}
// 2-D (rows x columns) unless the vector is a plain column.
std::vector<std::size_t> shape(const std::vector<double>& v, std::size_t columns) {
  if (columns == 1) return {};
  return {v.size() / columns, columns};
}
}  // namespace

void write_series(io::Hdf5File& f, const std::string& group, const std::vector<SeriesRow>& rows) {
  std::vector<double> column(rows.size());
  for (std::size_t c = 0; c < series_columns.size(); ++c) {
    for (std::size_t i = 0; i < rows.size(); ++i) column[i] = rows[i].*series_columns[c];
    f.write(group + "/" + series_column_names[c], column);
  }
  std::vector<double> tensor;
  tensor.reserve(rows.size() * 9);
  for (const auto& r : rows) tensor.insert(tensor.end(), r.stress_tensor_kPa.begin(), r.stress_tensor_kPa.end());
  f.write(group + "/stress_tensor_kPa", tensor, {rows.size(), 9});
}

std::vector<SeriesRow> read_series(const io::Hdf5File& f, const std::string& group) {
  std::vector<SeriesRow> rows;
  for (std::size_t c = 0; c < series_columns.size(); ++c) {
    const auto column = read_doubles(f, group + "/" + series_column_names[c]);
    if (c == 0) rows.resize(column.size());
    if (column.size() != rows.size()) throw RuntimeError("series columns of different lengths");
    for (std::size_t i = 0; i < rows.size(); ++i) rows[i].*series_columns[c] = column[i];
  }
  const auto tensor = read_doubles(f, group + "/stress_tensor_kPa");
  if (tensor.size() != rows.size() * 9) throw RuntimeError("stress_tensor_kPa has the wrong size");
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t k = 0; k < 9; ++k) rows[i].stress_tensor_kPa[k] = tensor[i * 9 + k];
  return rows;
}

void write_snapshot(io::Hdf5File& f, const std::string& group, const Snapshot& s) {
  f.ensure_group(group);
  f.set_attribute(group, "gamma", s.gamma);
  f.set_attribute(group, "cycle", s.cycle);
  f.set_attribute(group, "time_s", s.time_s);
  const std::string p = group + "/particles/", c = group + "/contacts/", w = group + "/top_wall/";
  f.write(p + "position", s.position, shape(s.position, 3));
  f.write(p + "radius", s.radius);
  f.write(p + "velocity", s.velocity, shape(s.velocity, 3));
  f.write(p + "rotation", s.rotation, shape(s.rotation, 3));
  f.write(p + "mu_r", s.mu_r);
  f.write(c + "pair", s.pair.data(), s.pair.size(), {s.pair.size() / 2, 2});
  f.write(c + "force", s.force, shape(s.force, 3));
  f.write(c + "branch", s.branch, shape(s.branch, 3));
  const std::vector<double> sliding(s.sliding.begin(), s.sliding.end());  // 0/1 as float64 (docs)
  f.write(c + "sliding", sliding);
  f.write(w + "x_mm", s.wall_x_mm);
  f.write(w + "tau_kPa", s.wall_tau_kPa);
  f.write(w + "sigma_z_kPa", s.wall_sigma_z_kPa);
}

Snapshot read_snapshot(const io::Hdf5File& f, const std::string& group) {
  Snapshot s;
  s.gamma = f.attribute_double(group, "gamma");
  s.cycle = f.attribute_double(group, "cycle");
  s.time_s = f.attribute_double(group, "time_s");
  const std::string p = group + "/particles/", c = group + "/contacts/", w = group + "/top_wall/";
  s.position = read_doubles(f, p + "position");
  s.radius = read_doubles(f, p + "radius");
  s.velocity = read_doubles(f, p + "velocity");
  s.rotation = read_doubles(f, p + "rotation");
  s.mu_r = read_doubles(f, p + "mu_r");
  f.read(c + "pair", s.pair);
  s.force = read_doubles(f, c + "force");
  s.branch = read_doubles(f, c + "branch");
  for (double v : read_doubles(f, c + "sliding")) s.sliding.push_back(static_cast<std::int8_t>(v));
  s.wall_x_mm = read_doubles(f, w + "x_mm");
  s.wall_tau_kPa = read_doubles(f, w + "tau_kPa");
  s.wall_sigma_z_kPa = read_doubles(f, w + "sigma_z_kPa");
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
  {
    io::Hdf5File file(partial.string(), io::Hdf5File::Mode::create);
    file.set_attribute("/", "test_id", identity.test_id);
    file.set_attribute("/", "protocol", identity.protocol);
    file.set_attribute("/", "engine_version", identity.engine_version);
    file.set_attribute("/", "build", identity.build);
    file.set_attribute("/", "spec", identity.spec_json);
    write_series(file, "/series", rows);
    file.ensure_group("/snapshots");
    for (std::size_t i = 0; i < snapshots.size(); ++i)
      write_snapshot(file, "/snapshots/" + snapshot_name(i), snapshots[i]);
  }
  std::filesystem::rename(partial, path);
}

}  // namespace shearlab::engine
