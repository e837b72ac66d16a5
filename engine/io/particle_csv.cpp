#include "engine/io/particle_csv.h"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "core/errors.h"

namespace shearlab::engine::io {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  return out;
}

double number(const std::string& s, const std::string& path, std::size_t line, const std::string& column) {
  double v = 0.0;
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, v);
  if (r.ec != std::errc() || r.ptr != end)
    throw InputError(path, "line " + std::to_string(line) + ", column " + column, "not a number: '" + s + "'");
  return v;
}

}  // namespace

std::vector<ParticleSpec> read_particle_csv(const std::string& path, const ParticleSpec& defaults) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the particle file");
  std::string line;
  std::size_t lineno = 0;
  std::map<std::string, std::size_t> col;
  std::vector<ParticleSpec> out;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto cells = split(line);
    if (col.empty()) {
      for (std::size_t k = 0; k < cells.size(); ++k) col[cells[k]] = k;
      for (const char* need : {"x", "y", "z", "radius"})
        if (!col.count(need))
          throw InputError(path, "line " + std::to_string(lineno), std::string("the header lacks column '") + need +
                                                                        "' (needs x,y,z,radius; optional id,density,"
                                                                        "mu_r,sphericity,vx,vy,vz)");
      continue;
    }
    auto get = [&](const char* name, double fallback) {
      const auto it = col.find(name);
      if (it == col.end()) return fallback;
      if (it->second >= cells.size())
        throw InputError(path, "line " + std::to_string(lineno), std::string("missing column '") + name + "'");
      return number(cells[it->second], path, lineno, name);
    };
    ParticleSpec s = defaults;
    s.position = Vec3(get("x", 0), get("y", 0), get("z", 0));
    s.radius = get("radius", 0);
    s.density = get("density", defaults.density);
    s.rolling_friction = get("mu_r", defaults.rolling_friction);
    s.sphericity = get("sphericity", defaults.sphericity);
    s.velocity = Vec3(get("vx", defaults.velocity.x()), get("vy", defaults.velocity.y()), get("vz", defaults.velocity.z()));
    s.id = static_cast<std::int64_t>(get("id", static_cast<double>(out.size())));
    if (!(s.radius > 0.0))
      throw InputError(path, "line " + std::to_string(lineno) + ", column radius", "must be > 0");
    if (!(s.density > 0.0))
      throw InputError(path, "line " + std::to_string(lineno) + ", column density", "must be > 0");
    out.push_back(s);
  }
  if (out.empty()) throw InputError(path, "", "no particles in the file");
  return out;
}

void write_particle_csv(const std::string& path, const Particles& p) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw RuntimeError("cannot write " + path);
  std::fprintf(f, "id,x,y,z,radius,density,mu_r,sphericity,vx,vy,vz,wx,wy,wz\n");
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    const Vec3& v = p.velocity[i];
    const Vec3& w = p.angular_velocity[i];
    std::fprintf(f, "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                 static_cast<long long>(p.id[i]), x.x(), x.y(), x.z(), p.radius[i], p.density[i],
                 p.rolling_friction[i], p.sphericity[i], v.x(), v.y(), v.z(), w.x(), w.y(), w.z());
  }
  std::fclose(f);
}

}  // namespace shearlab::engine::io
