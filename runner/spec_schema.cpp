#include "runner/spec_schema.h"

#include <cmath>
#include <set>
#include <sstream>

namespace shearlab::runner {
namespace {

using nlohmann::json;

// Six significant digits, unless that would name another number (2^53 - 1, the largest seed).
std::string num(double v) {
  std::ostringstream s;
  s << v;
  if (std::stod(s.str()) == v) return s.str();
  std::ostringstream exact;
  exact.precision(17);
  exact << v;
  return exact.str();
}

// Interval builders: o = open end, c = closed end.
Range oo(double a, double b) { return {Bound{a, false}, Bound{b, false}}; }
Range cc(double a, double b) { return {Bound{a, true}, Bound{b, true}}; }
Range oc(double a, double b) { return {Bound{a, false}, Bound{b, true}}; }
Range co(double a, double b) { return {Bound{a, true}, Bound{b, false}}; }
Range ge(double a) { return {Bound{a, true}, std::nullopt}; }
Range gt(double a) { return {Bound{a, false}, std::nullopt}; }
Range any() { return {}; }

SpecField field(std::string path, FieldType type, std::string unit, Range range, std::string doc) {
  SpecField f;
  f.path = std::move(path);
  f.type = type;
  f.unit = std::move(unit);
  f.range = range;
  f.doc = std::move(doc);
  return f;
}

SpecField with_default(SpecField f, json v) {
  f.default_value = std::move(v);
  f.has_default = true;
  return f;
}
SpecField required(SpecField f) {
  f.required = true;
  return f;
}
SpecField choices(SpecField f, std::vector<std::string> c) {
  f.choices = std::move(c);
  return f;
}
SpecField when(SpecField f, std::string path, std::vector<std::string> values) {
  f.when = Condition{std::move(path), std::move(values)};
  return f;
}

using T = FieldType;

std::vector<SpecField> build_table() {
  std::vector<SpecField> t;
  auto add = [&](SpecField f) { t.push_back(std::move(f)); };

  add(with_default(field("spec_version", T::integer, "-", cc(1, 1), "version of this spec layout"),
                   1));
  {
    auto f = required(
        field("test_id", T::string, "-", any(), "test identifier, e.g. DEM-CSS-U-200-012"));
    f.pattern = "[A-Za-z0-9._-]+";
    add(f);
  }
  add(required(choices(
      field("protocol", T::choice, "-", any(), "loading protocol"),
      {"drained_monotonic", "undrained_monotonic", "undrained_cyclic", "periodic_simple_shear",
       "periodic_drained_simple_shear"})));
  // Integers are exact in a double only up to 2^53 - 1 (JSON readers in other languages too).
  add(with_default(field("seed", T::integer, "-", cc(0, 9007199254740991.0), "random seed of specimen generation"),
                   1));

  // material: the `paper` set = Table 2
  add(with_default(choices(field("material.set", T::choice, "-", any(),
                                 "named defaults for the material fields (paper = Table 2)"),
                           {"paper"}),
                   "paper"));
  add(with_default(
      field("material.friction", T::number, "-", cc(0, 10), "interparticle friction mu"), 0.575));
  add(with_default(
      field("material.e_star_kPa", T::number, "kPa", oo(0, 1e9), "contact Young modulus E_mod"),
      4.0e5));
  add(with_default(
      field("material.kratio", T::number, "-", oc(0, 100), "normal / shear stiffness ratio"), 2.0));
  add(with_default(field("material.particle_density_kg_m3", T::number, "kg/m3", oo(0, 1e5),
                         "grain density (Gs 2.65)"),
                   2650.0));
  add(with_default(choices(field("material.rolling_mixing", T::choice, "-", any(),
                                 "how a contact mixes the two particles' mu_r"),
                           {"mean", "min"}),
                   "mean"));
  add(with_default(
      choices(field("material.rolling_friction", T::number_or_choice, "-", ge(0),
                    "rolling friction: from sphericity (paper eq. 3) or one number for all"),
              {"sphericity"}),
      "sphericity"));
  add(with_default(
      field("material.side_wall_friction", T::number, "-", cc(0, 10), "side wall friction"), 0.15));
  add(with_default(field("material.top_bottom_wall_friction", T::number, "-", cc(0, 10),
                         "top and bottom wall friction"),
                   1.0));
  // No default: absent means flat, and resolved specs (hence job hashes) of earlier campaigns
  // stay as they were.
  add(choices(field("material.plate_roughness", T::choice, "-", any(),
                    "top and bottom plates: flat (the paper's) or glued_grains (one layer of d50 "
                    "grains fixed to each)"),
              {"flat", "glued_grains"}));
  add(with_default(
      field("material.normal_damping_ratio", T::number, "-", co(0, 1), "normal contact damping"),
      0.0));
  add(with_default(
      field("material.shear_damping_ratio", T::number, "-", co(0, 1), "shear contact damping"),
      0.0));

  // psd: cumulative by mass
  add(with_default(choices(field("psd.kind", T::choice, "-", any(), "how the grading is given"),
                           {"uniform_by_mass", "table", "file"}),
                   "uniform_by_mass"));
  add(when(
      with_default(field("psd.d_min_mm", T::number, "mm", oo(0, 1e3), "smallest diameter"), 1.0),
      "psd.kind", {"uniform_by_mass"}));
  add(when(
      with_default(field("psd.d_max_mm", T::number, "mm", oo(0, 1e3), "largest diameter"), 2.0),
      "psd.kind", {"uniform_by_mass"}));
  add(when(required(field("psd.d_mm", T::number_array, "mm", oo(0, 1e3), "increasing sizes")),
           "psd.kind", {"table"}));
  add(when(required(field("psd.passing", T::number_array, "-", cc(0, 1),
                          "mass fraction passing, non-decreasing, ends at 1")),
           "psd.kind", {"table"}));
  add(when(required(field("psd.path", T::string, "-", any(),
                          "CSV d_mm,passing, relative to the campaign file")),
           "psd.kind", {"file"}));
  {
    auto f = when(field("psd.file_sha256", T::string, "-", any(),
                        "SHA-256 of the file; filled in when resolved, checked when given"),
                  "psd.kind", {"file"});
    f.pattern = "[0-9a-f]{64}";
    add(f);
  }

  // sphericity distribution
  add(with_default(
      choices(field("sphericity.kind", T::choice, "-", any(), "how the sphericity S is given"),
              {"constant", "uniform", "table", "file"}),
      "constant"));
  add(when(
      with_default(field("sphericity.value", T::number, "-", oc(0, 1), "S of every grain"), 0.9),
      "sphericity.kind", {"constant"}));
  add(when(required(field("sphericity.min", T::number, "-", oc(0, 1), "smallest S")),
           "sphericity.kind", {"uniform"}));
  add(when(required(field("sphericity.max", T::number, "-", oc(0, 1), "largest S")),
           "sphericity.kind", {"uniform"}));
  add(when(required(field("sphericity.s", T::number_array, "-", oc(0, 1), "increasing S values")),
           "sphericity.kind", {"table"}));
  add(when(required(field("sphericity.cdf", T::number_array, "-", cc(0, 1),
                          "cumulative fraction, ends at 1")),
           "sphericity.kind", {"table"}));
  add(when(required(field("sphericity.path", T::string, "-", any(),
                          "CSV s,cdf, relative to the campaign file")),
           "sphericity.kind", {"file"}));
  {
    auto f = when(field("sphericity.file_sha256", T::string, "-", any(),
                        "SHA-256 of the file; filled in when resolved, checked when given"),
                  "sphericity.kind", {"file"});
    f.pattern = "[0-9a-f]{64}";
    add(f);
  }

  // specimen
  add(with_default(field("specimen.length_mm", T::number, "mm", oc(0, 1e4), "specimen length (x)"),
                   70.0));
  add(with_default(field("specimen.height_mm", T::number, "mm", oc(0, 1e4), "specimen height (z)"),
                   30.0));
  add(with_default(field("specimen.thickness_dmax", T::number, "d_max", ge(2.4),
                         "periodic out-of-plane thickness in d_max"),
                   2.5));
  add(required(
      field("specimen.e0", T::number, "-", co(0.5, 2),
            "target void ratio after consolidation (spheres pack no denser than e = 0.5)")));
  add(with_default(field("specimen.generation_friction", T::number_or_null, "-", cc(0, 10),
                         "friction while the radii grow (null = automatic: lowered until the grown "
                         "packing holds e0)"),
                   nullptr));

  add(required(field("consolidation.sigma_z0_kPa", T::number, "kPa", oc(0, 1e5),
                     "vertical consolidation stress")));

  // shear
  add(with_default(field("shear.gamma_max", T::number, "-", oc(0, 2), "monotonic end shear strain"),
                   0.25));
  add(when(required(field("shear.csr", T::number, "-", oo(0, 1),
                          "cyclic stress ratio tau_cyc / sigma_z0")),
           "protocol", {"undrained_cyclic"}));
  add(with_default(field("shear.n_cycles_max", T::integer, "-", cc(1, 1e5), "cyclic cap on cycles"),
                   50));
  add(with_default(field("shear.inertial_number_max", T::number, "-", oo(0, 1),
                         "inertial number limit; picks the strain rate / period"),
                   1e-4));
  add(with_default(field("shear.strain_rate_per_s", T::number_or_null, "1/s", gt(0),
                         "shear strain rate (null = automatic from inertial_number_max)"),
                   nullptr));
  add(with_default(
      field("shear.period_s", T::number_or_null, "s", gt(0), "cyclic period (null = automatic)"),
      nullptr));

  add(with_default(choices(field("stop.liquefaction", T::choice, "-", any(),
                                 "liquefaction criterion that stops a cyclic test"),
                           {"gamma_da_7.5", "gamma_sa_3.75", "ru_0.95", "failure_line"}),
                   "gamma_da_7.5"));
  add(with_default(field("stop.failure_line_tan_phi", T::number, "-", oc(0, 5),
                         "tan(phi) of the failure_line criterion |tau| = sigma'_z tan(phi) (ASSUMED "
                         "0.6: the paper gives no phi for its DEM)"),
                   0.6));

  // numerics
  add(with_default(field("numerics.timestep_safety", T::number, "-", oc(0, 1),
                         "fraction of the critical time step"),
                   0.2));
  add(with_default(
      field("numerics.local_damping", T::number, "-", co(0, 1), "local (Cundall) damping"), 0.7));
  add(with_default(
      field("numerics.density_scaling", T::number, "-", ge(1), "density scaling factor"), 1.0));
  add(with_default(
      field("numerics.output_points", T::integer, "-", cc(10, 1e6), "time-series rows per test"), 400));
  add(with_default(
      field("numerics.snapshot_gammas", T::number_array, "-", ge(0), "monotonic snapshot strains"),
      json::array({0.0, 0.1, 0.2})));
  add(with_default(
      field("numerics.snapshot_cycles", T::integer_array, "-", cc(0, 1e5), "cyclic snapshot cycles"),
      json::array({0, 1, 5})));
  add(with_default(field("numerics.checkpoint_interval_s", T::number, "s", gt(0),
                         "wall-clock seconds between checkpoints"),
                   60.0));
  return t;
}

}  // namespace

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  if (lo && (lo->inclusive ? x < lo->value : x <= lo->value)) return false;
  if (hi && (hi->inclusive ? x > hi->value : x >= hi->value)) return false;
  return true;
}

std::string Range::text() const {
  if (lo && hi) {
    return std::string(lo->inclusive ? "[" : "(") + num(lo->value) + ", " + num(hi->value) +
           (hi->inclusive ? "]" : ")");
  }
  if (lo) return std::string(lo->inclusive ? ">= " : "> ") + num(lo->value);
  if (hi) return std::string(hi->inclusive ? "<= " : "< ") + num(hi->value);
  return "any";
}

const std::vector<SpecField>& test_spec_fields() {
  static const std::vector<SpecField> table = build_table();
  return table;
}

std::vector<std::string> test_spec_objects() {
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const auto& f : test_spec_fields()) {
    const auto dot = f.path.find('.');
    if (dot == std::string::npos) continue;
    const auto obj = f.path.substr(0, dot);
    if (seen.insert(obj).second) out.push_back(obj);
  }
  return out;
}

const SpecField* find_spec_field(const std::string& path) {
  for (const auto& f : test_spec_fields()) {
    if (f.path == path) return &f;
  }
  return nullptr;
}

std::string join_path(const std::string& prefix, const std::string& path) {
  if (prefix.empty()) return path;
  if (path.empty()) return prefix;
  return prefix + "." + path;
}

}  // namespace shearlab::runner
