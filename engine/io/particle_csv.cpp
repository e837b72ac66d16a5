#include "engine/io/particle_csv.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/errors.h"
#include "core/format.h"
#include "engine/io/output_file.h"

namespace shearlab::engine::io {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The columns write_particle_csv writes, so that final_particles.csv reads back whole,
// with the ranges of the scene file's JSON fields (cli/scene_json.cpp): both ways in are
// checked alike. The order is that of Col.
enum Col { kId, kX, kY, kZ, kRadius, kDensity, kMuR, kSphericity, kVx, kVy, kVz, kWx, kWy, kWz,
           kColumnCount };
struct Column {
  const char* name;
  double lo, hi;
  bool lo_open;
};
constexpr std::array<Column, kColumnCount> kColumns = {{{"id", 0, 9e15, false},
                                                        {"x", -kInf, kInf, false},
                                                        {"y", -kInf, kInf, false},
                                                        {"z", -kInf, kInf, false},
                                                        {"radius", 0, 1e3, true},
                                                        {"density", 0, 1e6, true},
                                                        {"mu_r", 0, 100, false},
                                                        {"sphericity", 0, 1, true},
                                                        {"vx", -kInf, kInf, false},
                                                        {"vy", -kInf, kInf, false},
                                                        {"vz", -kInf, kInf, false},
                                                        {"wx", -kInf, kInf, false},
                                                        {"wy", -kInf, kInf, false},
                                                        {"wz", -kInf, kInf, false}}};
constexpr Col kRequired[] = {kX, kY, kZ, kRadius};

std::string known_columns() {
  std::string s;
  for (const Column& c : kColumns) s += (s.empty() ? "" : ",") + std::string(c.name);
  return s + " (x,y,z,radius required)";
}

std::string where(std::size_t line, const std::string& column = "") {
  return "line " + std::to_string(line) + (column.empty() ? "" : ", column " + column);
}

std::string trim(const std::string& cell) {
  const auto b = cell.find_first_not_of(" \t\r");
  const auto e = cell.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : cell.substr(b, e - b + 1);
}

// Every comma separates two cells, a trailing one too (an empty last cell is not dropped).
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    out.push_back(
        trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

double number(const std::string& s, const std::string& path, std::size_t line,
              const std::string& column) {
  double v = 0.0;
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, v);
  if (r.ec != std::errc() || r.ptr != end)
    throw InputError(path, where(line, column), "not a number: '" + s + "'");
  return v;
}

double checked(const std::string& s, Col c, const std::string& path, std::size_t line) {
  const Column& k = kColumns[c];
  if (c == kId) {
    // An integer, not a real rounded or wrapped into one (7.0 is accepted, 3.9 is not).
    std::int64_t n = 0;
    const char* end = s.data() + s.size();
    const auto r = std::from_chars(s.data(), end, n);
    double v = (r.ec == std::errc() && r.ptr == end) ? static_cast<double>(n) : std::nan("");
    if (std::isnan(v)) {
      const auto d = std::from_chars(s.data(), end, v);
      if (d.ec != std::errc() || d.ptr != end) v = std::nan("");
    }
    if (!(v >= k.lo && v <= k.hi && v == std::floor(v)))
      throw InputError(path, where(line, k.name),
                       "must be an integer in [0, " +
                           std::to_string(static_cast<std::int64_t>(k.hi)) + "], got '" + s + "'");
    return v;
  }
  const double v = number(s, path, line, k.name);
  if (!std::isfinite(v))
    throw InputError(path, where(line, k.name), "must be finite, got '" + s + "'");
  if (!((k.lo_open ? v > k.lo : v >= k.lo) && v <= k.hi))
    throw InputError(path, where(line, k.name),
                     "must be in " + std::string(k.lo_open ? "(" : "[") + format_number(k.lo) + ", " +
                         format_number(k.hi) + "], got '" + s + "'");
  return v;
}

// The header: each cell names a known column, once; the required ones are all there.
std::vector<Col> read_header(const std::vector<std::string>& cells, const std::string& path,
                             std::size_t line) {
  std::vector<Col> order;
  std::array<bool, kColumnCount> seen{};
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const std::string& name = cells[k];
    if (name.empty())
      throw InputError(path, where(line, std::to_string(k + 1)),
                       "empty column name; the known columns are " + known_columns());
    int c = 0;
    while (c < kColumnCount && name != kColumns[c].name) ++c;
    if (c == kColumnCount) {
      double v = 0.0;
      const auto r = std::from_chars(name.data(), name.data() + name.size(), v);
      const bool numeric = r.ec == std::errc() && r.ptr == name.data() + name.size();
      throw InputError(path, where(line, name),
                       std::string(numeric ? "a number where the header must name the columns"
                                           : "unknown column") +
                           "; the known columns are " + known_columns());
    }
    if (seen[c])
      throw InputError(path, where(line, name), "the column appears twice in the header");
    seen[c] = true;
    order.push_back(static_cast<Col>(c));
  }
  for (const Col need : kRequired)
    if (!seen[need])
      throw InputError(path, where(line),
                       std::string("the header lacks column '") + kColumns[need].name +
                           "'; the known columns are " + known_columns());
  return order;
}

}  // namespace

std::vector<ParticleSpec> read_particle_csv(const std::string& path, const ParticleSpec& defaults) {
  if (std::filesystem::is_directory(path))
    throw InputError(path, "", "is a folder, not a particle file");
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the particle file");
  std::string line;
  std::size_t lineno = 0;
  std::vector<Col> order;
  std::vector<ParticleSpec> out;
  while (std::getline(in, line)) {
    ++lineno;
    // A UTF-8 byte-order mark (some spreadsheets write one) is not part of the first name.
    if (lineno == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    const auto cells = split(line);
    if (order.empty()) {
      order = read_header(cells, path, lineno);
      continue;
    }
    if (cells.size() > order.size())
      throw InputError(path, where(lineno),
                       "has " + std::to_string(cells.size()) + " cells, the header only " +
                           std::to_string(order.size()));
    if (cells.size() < order.size())
      throw InputError(path, where(lineno),
                       std::string("missing column '") + kColumns[order[cells.size()]].name +
                           "' (" + std::to_string(cells.size()) + " cells, the header has " +
                           std::to_string(order.size()) + ")");
    std::array<double, kColumnCount> v{};
    std::array<bool, kColumnCount> given{};
    for (std::size_t k = 0; k < cells.size(); ++k) {
      v[order[k]] = checked(cells[k], order[k], path, lineno);
      given[order[k]] = true;
    }
    auto get = [&](Col c, double fallback) { return given[c] ? v[c] : fallback; };
    ParticleSpec s = defaults;
    s.position = Vec3(v[kX], v[kY], v[kZ]);
    s.radius = v[kRadius];
    s.density = get(kDensity, defaults.density);
    s.rolling_friction = get(kMuR, defaults.rolling_friction);
    s.sphericity = get(kSphericity, defaults.sphericity);
    s.velocity = Vec3(get(kVx, defaults.velocity.x()), get(kVy, defaults.velocity.y()),
                      get(kVz, defaults.velocity.z()));
    s.angular_velocity =
        Vec3(get(kWx, defaults.angular_velocity.x()), get(kWy, defaults.angular_velocity.y()),
             get(kWz, defaults.angular_velocity.z()));
    s.id = static_cast<std::int64_t>(get(kId, static_cast<double>(out.size())));
    out.push_back(s);
  }
  if (out.empty()) throw InputError(path, "", "no particles in the file");
  return out;
}

void write_particle_csv(const std::string& path, const Particles& p) {
  OutputFile file(path);
  std::FILE* f = file.stream();
  std::fprintf(f, "id,x,y,z,radius,density,mu_r,sphericity,vx,vy,vz,wx,wy,wz\n");
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    const Vec3& v = p.velocity[i];
    const Vec3& w = p.angular_velocity[i];
    std::fprintf(f, "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                 static_cast<long long>(p.id[i]), x.x(), x.y(), x.z(), p.radius[i], p.density[i],
                 p.rolling_friction[i], p.sphericity[i], v.x(), v.y(), v.z(), w.x(), w.y(), w.z());
  }
  file.commit();
}

}  // namespace shearlab::engine::io
