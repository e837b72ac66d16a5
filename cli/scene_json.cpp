#include "cli/scene_json.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <set>

#include "core/errors.h"
#include "core/format.h"
#include "engine/io/particle_csv.h"

namespace shearlab::cli {

using nlohmann::json;
using engine::Vec3;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A value as the file gives it, cut short (an error must not quote a whole particle list).
std::string shown(const json& v) {
  std::string s = v.dump();
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

// One object being read: knows its JSON path and rejects unknown keys.
class Fields {
 public:
  Fields(const json& j, std::string path, const std::string& source) : j_(j), path_(std::move(path)), source_(source) {
    if (!j_.is_object())
      throw InputError(source_, path_.empty() ? "(top level)" : path_, "must be an object, got " + shown(j_));
  }
  std::string at(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  // A field given as null is given: it is refused by its type, never read as its default.
  bool has(const std::string& key) {
    seen_.insert(key);
    return j_.contains(key);
  }
  const json& raw(const std::string& key) {
    seen_.insert(key);
    return j_.at(key);
  }
  double number(const std::string& key, double fallback, double lo, double hi, bool lo_open = false) {
    if (!has(key)) return fallback;
    const json& v = j_.at(key);
    const std::string range = std::string(lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) + "]";
    if (!v.is_number()) throw InputError(source_, at(key), "must be a number in " + range + ", got " + shown(v));
    const double x = v.get<double>();
    const bool ok = (lo_open ? x > lo : x >= lo) && x <= hi && std::isfinite(x);
    if (!ok) throw InputError(source_, at(key), "must be in " + range + ", got " + format_number(x));
    return x;
  }
  // A whole number: 3 or 3.0, not 3.7 (a count or a label must not be truncated silently).
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) {
    if (!has(key)) return fallback;
    const json& v = j_.at(key);
    // Appended piece by piece: "[" + std::string&& trips GCC 12's -Wrestrict (a false positive).
    std::string range = "[";
    range.append(std::to_string(lo)).append(", ").append(std::to_string(hi)).append("]");
    if (!v.is_number()) throw error(key, "must be an integer in " + range + ", got " + shown(v));
    if (v.is_number_unsigned() || v.is_number_integer()) {
      // Compared as unsigned first: a uint64 above INT64_MAX must not wrap to a negative.
      const bool fits = v.is_number_unsigned() ? v.get<std::uint64_t>() <= static_cast<std::uint64_t>(hi)
                                               : v.get<std::int64_t>() >= lo && v.get<std::int64_t>() <= hi;
      if (!fits) throw error(key, "must be an integer in " + range + ", got " + v.dump());
      return v.get<std::int64_t>();
    }
    const double x = v.get<double>();
    if (!(x == std::floor(x) && x >= static_cast<double>(lo) && x <= static_cast<double>(hi)))
      throw error(key, "must be an integer in " + range + ", got " + format_number(x));
    return static_cast<std::int64_t>(x);
  }
  bool boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    if (!j_.at(key).is_boolean()) throw InputError(source_, at(key), "must be true or false, got " + shown(j_.at(key)));
    return j_.at(key).get<bool>();
  }
  std::string text(const std::string& key, const std::string& fallback, const std::set<std::string>& allowed = {}) {
    if (!has(key)) return fallback;
    if (!j_.at(key).is_string()) throw InputError(source_, at(key), "must be a string, got " + shown(j_.at(key)));
    const std::string s = j_.at(key).get<std::string>();
    if (!allowed.empty() && !allowed.count(s)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : " | ") + a;
      throw InputError(source_, at(key), "must be one of " + list + ", got '" + s + "'");
    }
    return s;
  }
  Vec3 vec3(const std::string& key, const Vec3& fallback, bool unit = false) {
    if (!has(key)) return fallback;
    const json& v = j_.at(key);
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
      throw InputError(source_, at(key), "must be an array of three numbers, got " + shown(v));
    Vec3 x(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
    if (!x.allFinite()) throw InputError(source_, at(key), "must be finite");
    if (unit) {
      if (!(x.norm() > 0.0)) throw InputError(source_, at(key), "must be a non-zero direction");
      x.normalize();
    }
    return x;
  }
  InputError error(const std::string& key, const std::string& message) const {
    return InputError(source_, at(key), message);
  }
  // Rejects keys the format does not know (a typo must not pass silently).
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!seen_.count(it.key()) && it.key().rfind("//", 0) != 0)
        throw InputError(source_, at(it.key()), "unknown field");
  }

 private:
  const json& j_;
  std::string path_;
  const std::string& source_;
  std::set<std::string> seen_;
};

engine::ContactModel read_contact(Fields f) {
  engine::ContactModel m;
  const std::string rule = f.text("stiffness", "deformability", {"deformability", "given"});
  m.stiffness_rule = rule == "given" ? engine::StiffnessRule::given : engine::StiffnessRule::deformability;
  // Each rule reads its own fields only: a field of the other rule would be ignored, so it
  // is refused. ks may be 0 under "given" (no shear spring, hence no rolling spring either:
  // the contact law skips both), but it must be said.
  if (m.stiffness_rule == engine::StiffnessRule::given) {
    for (const char* other : {"e_star_Pa", "kratio"})
      if (f.has(other)) throw f.error(other, "applies to \"stiffness\": \"deformability\" only, not \"given\"");
    if (!f.has("kn_N_m")) throw f.error("kn_N_m", "is required with \"stiffness\": \"given\", in (0, inf)");
    if (!f.has("ks_N_m")) throw f.error("ks_N_m", "is required with \"stiffness\": \"given\", in [0, inf)");
    m.kn = f.number("kn_N_m", 0.0, 0, kInf, true);
    m.ks = f.number("ks_N_m", 0.0, 0, kInf);
  } else {
    for (const char* other : {"kn_N_m", "ks_N_m"})
      if (f.has(other)) throw f.error(other, "applies to \"stiffness\": \"given\" only, not \"deformability\"");
    m.e_star = f.number("e_star_Pa", m.e_star, 0, kInf, true);
    m.kratio = f.number("kratio", m.kratio, 0, 100, true);
  }
  m.friction = f.number("friction", m.friction, 0, 10);
  m.normal_damping_ratio = f.number("normal_damping_ratio", 0.0, 0, 0.999999);
  m.shear_damping_ratio = f.number("shear_damping_ratio", 0.0, 0, 0.999999);
  m.normal_viscosity = f.number("normal_viscosity_per_s", 0.0, 0, kInf);
  m.rolling_resistance = f.boolean("rolling_resistance", true);
  const std::string mix = f.text("rolling_mixing", "mean", {"mean", "min"});
  m.rolling_mixing = mix == "min" ? engine::RollingMixing::min : engine::RollingMixing::mean;
  m.no_tension = f.boolean("no_tension", true);
  f.finish();
  return m;
}

engine::ParticleSpec read_particle(Fields f, const engine::ParticleSpec& d) {
  engine::ParticleSpec p = d;
  if (!f.has("position_m")) throw f.error("position_m", "is required");
  p.position = f.vec3("position_m", d.position);
  if (!f.has("radius_m") && !(d.radius > 0.0)) throw f.error("radius_m", "is required");
  p.radius = f.number("radius_m", d.radius, 0, 1e3, true);
  p.density = f.number("density_kg_m3", d.density, 0, 1e6, true);
  p.rolling_friction = f.number("rolling_friction", d.rolling_friction, 0, 100);
  p.sphericity = f.number("sphericity", d.sphericity, 0, 1, true);
  p.velocity = f.vec3("velocity_m_s", d.velocity);
  p.angular_velocity = f.vec3("angular_velocity_rad_s", d.angular_velocity);
  p.id = f.integer("id", d.id, 0, 9'000'000'000'000'000);
  f.finish();
  return p;
}

engine::Wall read_wall(Fields f, std::size_t index) {
  engine::Wall w;
  w.name = f.text("name", "wall" + std::to_string(index));
  if (!f.has("point_m")) throw f.error("point_m", "is required");
  if (!f.has("normal")) throw f.error("normal", "is required");
  w.point = f.vec3("point_m", w.point);
  w.normal = f.vec3("normal", w.normal, true);
  // Default in-plane axis: the global axis least aligned with the normal, projected.
  Vec3 guess = std::abs(w.normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  Vec3 u = f.vec3("axis_u", guess, true);
  u -= u.dot(w.normal) * w.normal;
  if (!(u.norm() > 1e-9)) throw f.error("axis_u", "must not be parallel to the normal");
  w.axis_u = u.normalized();
  w.half_u = f.number("half_u_m", kInf, 0, kInf, true);
  w.half_v = f.number("half_v_m", kInf, 0, kInf, true);
  w.friction = f.number("friction", 0.5, 0, 10);
  if (f.has("rolling_friction")) {
    const json& r = f.raw("rolling_friction");
    if (r.is_string() && r.get<std::string>() == "particle") {
      w.rolling_friction = -1.0;
    } else if (r.is_number() && r.get<double>() >= 0.0) {
      w.rolling_friction = r.get<double>();
    } else {
      throw f.error("rolling_friction", "must be \"particle\" or a number >= 0, got " + shown(r));
    }
  }
  w.velocity = f.vec3("velocity_m_s", Vec3::Zero());
  w.angular_velocity = f.vec3("angular_velocity_rad_s", Vec3::Zero());
  w.hinge = f.vec3("hinge_m", w.point);
  f.finish();
  return w;
}

}  // namespace

engine::Scene scene_from_json(const json& j, const std::string& source, const std::string& base_dir) {
  try {
    engine::Scene s;
    Fields top(j, "", source);
    const double version = top.number("scene_version", 1, 1, 1);
    (void)version;
    s.name = top.text("name", "scene");
    if (top.has("contact")) s.settings.contact = read_contact(Fields(top.raw("contact"), "contact", source));
    if (top.has("numerics")) {
      Fields n(top.raw("numerics"), "numerics", source);
      s.settings.timestep = n.number("timestep_s", 0.0, 0, 1);
      s.settings.timestep_safety = n.number("timestep_safety", 0.2, 0, 1, true);
      s.settings.local_damping = n.number("local_damping", 0.0, 0, 0.999999);
      s.settings.density_scaling = n.number("density_scaling", 1.0, 1, 1e12);
      s.settings.skin = n.number("skin_m", 0.0, 0, kInf);
      s.settings.threads = static_cast<int>(n.integer("threads", 1, 0, 1024));
      s.settings.seed = static_cast<std::uint64_t>(n.integer("seed", 1, 0, 9'000'000'000'000'000));
      n.finish();
    } else {
      s.settings.local_damping = 0.0;
    }
    s.settings.gravity = top.vec3("gravity_m_s2", Vec3::Zero());
    if (top.has("box")) {
      Fields b(top.raw("box"), "box", source);
      s.cell.lo = b.vec3("lo_m", Vec3::Zero());
      s.cell.hi = b.vec3("hi_m", Vec3::Zero());
      if (b.has("periodic")) {
        const json& p = b.raw("periodic");
        if (!p.is_array() || p.size() != 3 || !p[0].is_boolean() || !p[1].is_boolean() || !p[2].is_boolean())
          throw InputError(source, "box.periodic", "must be three booleans [x, y, z]");
        s.cell.periodic = {p[0].get<bool>(), p[1].get<bool>(), p[2].get<bool>()};
      }
      s.cell.shear_rate = b.number("shear_rate_per_s", 0.0, -1e9, 1e9);
      b.finish();
      for (int a = 0; a < 3; ++a)
        if (s.cell.periodic[a] && !(s.cell.hi[a] > s.cell.lo[a]))
          throw InputError(source, "box.hi_m", "must exceed box.lo_m along every periodic axis");
      if (s.cell.shear_rate != 0.0 && !(s.cell.periodic[0] && s.cell.periodic[2]))
        throw InputError(source, "box.shear_rate_per_s", "needs a box periodic in x and z");
    }
    engine::ParticleSpec defaults;
    defaults.radius = 0.0;
    if (top.has("particle_defaults")) {
      Fields d(top.raw("particle_defaults"), "particle_defaults", source);
      defaults.radius = d.number("radius_m", 0.0, 0, 1e3);
      defaults.density = d.number("density_kg_m3", defaults.density, 0, 1e6, true);
      defaults.rolling_friction = d.number("rolling_friction", 0.0, 0, 100);
      defaults.sphericity = d.number("sphericity", 1.0, 0, 1, true);
      d.finish();
    }
    if (top.has("particles")) {
      const json& arr = top.raw("particles");
      if (!arr.is_array()) throw InputError(source, "particles", "must be an array of objects");
      for (std::size_t i = 0; i < arr.size(); ++i)
        s.particles.push_back(read_particle(Fields(arr[i], "particles[" + std::to_string(i) + "]", source), defaults));
    }
    s.inputs.push_back(source);
    if (top.has("particles_csv")) {
      const std::string rel = top.text("particles_csv", "");
      if (rel.empty()) throw top.error("particles_csv", "must name a CSV file");
      const std::filesystem::path p = std::filesystem::path(rel).is_absolute() ? std::filesystem::path(rel) : std::filesystem::path(base_dir) / rel;
      s.particles_csv = p.string();
      s.inputs.push_back(p);
      auto more = engine::io::read_particle_csv(p.string(), defaults);
      s.particles.insert(s.particles.end(), more.begin(), more.end());
    }
    if (s.particles.empty()) throw InputError(source, "particles", "the scene needs particles (\"particles\" or \"particles_csv\")");
    // A position on a periodic axis is wrapped into the box; one far outside it is a mistake
    // (and 1e12 m wrapped into a 1 cm box keeps few of its digits).
    const std::size_t inline_count = top.has("particles") ? top.raw("particles").size() : 0;
    for (std::size_t i = 0; i < s.particles.size(); ++i)
      for (int a = 0; a < 3; ++a) {
        if (!s.cell.periodic[a]) continue;
        const double x = s.particles[i].position[a], lo = s.cell.lo[a], hi = s.cell.hi[a], l = hi - lo;
        if (x >= lo - l && x <= hi + l) continue;
        const std::string field = i < inline_count
                                      ? "particles[" + std::to_string(i) + "].position_m"
                                      : "particles_csv (particle " + std::to_string(i - inline_count) + ")";
        throw InputError(source, field,
                         std::string("its ") + "xyz"[a] + " must be in [" + format_number(lo - l) + ", " +
                             format_number(hi + l) + "] (the periodic box and one length either side), got " +
                             format_number(x));
      }
    if (top.has("walls")) {
      const json& arr = top.raw("walls");
      if (!arr.is_array()) throw InputError(source, "walls", "must be an array of objects");
      for (std::size_t i = 0; i < arr.size(); ++i)
        s.walls.push_back(read_wall(Fields(arr[i], "walls[" + std::to_string(i) + "]", source), i));
    }
    if (!top.has("duration_s")) throw InputError(source, "duration_s", "is required");
    s.duration_s = top.number("duration_s", 0.0, 0, 1e9, true);
    if (top.has("output")) {
      Fields o(top.raw("output"), "output", source);
      s.output.interval_s = o.number("interval_s", 0.0, 0, 1e9);
      s.output.csv = o.boolean("csv", false);
      s.output.snapshots = o.boolean("snapshots", true);
      o.finish();
    }
    top.finish();
    s.spec_text = j.dump();
    s.source = source;
    return s;
  } catch (const InputError& e) {
    throw e.in(source);  // messages built deep inside lack the file name
  }
}

}  // namespace shearlab::cli
