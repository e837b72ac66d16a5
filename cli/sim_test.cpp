#include "cli/sim_test.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "cli/out_dir.h"
#include "core/errors.h"
#include "core/version.h"
#include "engine/io/output_file.h"
#include "engine/protocols/simple_shear_test.h"
#include "runner/stop_signal.h"
#include "runner/test_spec.h"

namespace shearlab::cli {

using nlohmann::json;
using namespace shearlab::engine;

namespace {

Protocol protocol_from(const std::string& name) {
  if (name == "drained_monotonic") return Protocol::drained_monotonic;
  if (name == "undrained_monotonic") return Protocol::undrained_monotonic;
  if (name == "undrained_cyclic") return Protocol::undrained_cyclic;
  if (name == "periodic_drained_simple_shear") return Protocol::periodic_drained_simple_shear;
  return Protocol::periodic_simple_shear;  // the resolver allows nothing else
}

std::optional<double> number_or_null(const json& v) {
  if (v.is_null()) return std::nullopt;
  return v.get<double>();
}

}  // namespace

TestDefinition test_definition_from_json(const json& r, const std::string& source) {
  TestDefinition t;
  t.source = source;
  t.test_id = r.at("test_id").get<std::string>();
  t.protocol = protocol_from(r.at("protocol").get<std::string>());
  t.seed = r.at("seed").get<std::uint64_t>();

  const json& m = r.at("material");
  t.material.friction = m.at("friction").get<double>();
  t.material.e_star = m.at("e_star_kPa").get<double>() * 1e3;
  t.material.kratio = m.at("kratio").get<double>();
  t.material.particle_density = m.at("particle_density_kg_m3").get<double>();
  t.material.rolling_mixing = m.at("rolling_mixing").get<std::string>() == "min" ? RollingMixing::min : RollingMixing::mean;
  if (m.at("rolling_friction").is_number()) t.material.rolling_friction = m.at("rolling_friction").get<double>();
  t.material.side_wall_friction = m.at("side_wall_friction").get<double>();
  t.material.top_bottom_wall_friction = m.at("top_bottom_wall_friction").get<double>();
  // No default filled in (absent = flat), so the specs and hashes of earlier jobs stay as they were.
  if (m.contains("plate_roughness")) {
    const std::string rough = m.at("plate_roughness").get<std::string>();
    if (rough == "glued_grains") {
      t.material.plate_roughness = PlateRoughness::glued_grains;
    } else if (rough != "flat") {
      throw InputError(source, "material.plate_roughness",
                       "\"" + rough + "\" is not one of: flat, glued_grains");
    }
  }
  t.material.normal_damping_ratio = m.at("normal_damping_ratio").get<double>();
  t.material.shear_damping_ratio = m.at("shear_damping_ratio").get<double>();

  const json& psd = r.at("psd");
  const std::string kind = psd.at("kind").get<std::string>();
  if (kind == "uniform_by_mass") {
    // ASSUMPTION when left at 1-2 mm: the decogravel PSD is only in the paper's Fig. 1a.
    const double lo = psd.at("d_min_mm").get<double>(), hi = psd.at("d_max_mm").get<double>();
    if (!(hi > lo)) throw InputError(source, "psd.d_max_mm", "must be above psd.d_min_mm");
    t.psd = GradingCurve::uniform_by_mass(lo * 1e-3, hi * 1e-3);
    t.psd_is_assumed_default = lo == 1.0 && hi == 2.0;
  } else if (kind == "table") {
    for (double d : psd.at("d_mm")) t.psd.d_m.push_back(d * 1e-3);
    t.psd.passing = psd.at("passing").get<std::vector<double>>();
  } else {
    t.psd = read_grading_csv(psd.at("path").get<std::string>());
  }

  const json& sph = r.at("sphericity");
  const std::string skind = sph.at("kind").get<std::string>();
  if (skind == "constant") {
    t.sphericity = SphericityDistribution::constant(sph.at("value").get<double>());
  } else if (skind == "uniform") {
    t.sphericity = SphericityDistribution::uniform(sph.at("min").get<double>(), sph.at("max").get<double>());
  } else if (skind == "table") {
    t.sphericity = {sph.at("s").get<std::vector<double>>(), sph.at("cdf").get<std::vector<double>>()};
  } else {
    t.sphericity = read_sphericity_csv(sph.at("path").get<std::string>());
  }

  const json& sp = r.at("specimen");
  t.specimen.length = sp.at("length_mm").get<double>() * 1e-3;
  t.specimen.height = sp.at("height_mm").get<double>() * 1e-3;
  t.specimen.thickness_dmax = sp.at("thickness_dmax").get<double>();
  t.specimen.e0 = sp.at("e0").get<double>();
  t.specimen.generation_friction = number_or_null(sp.at("generation_friction"));
  t.sigma_z0 = r.at("consolidation").at("sigma_z0_kPa").get<double>() * 1e3;

  const json& sh = r.at("shear");
  t.shear.gamma_max = sh.at("gamma_max").get<double>();
  if (sh.contains("csr")) t.shear.csr = sh.at("csr").get<double>();
  t.shear.n_cycles_max = sh.at("n_cycles_max").get<int>();
  t.shear.inertial_number_max = sh.at("inertial_number_max").get<double>();
  t.shear.strain_rate = number_or_null(sh.at("strain_rate_per_s"));
  t.shear.period = number_or_null(sh.at("period_s"));
  t.stop = *liquefaction_criterion_from_name(r.at("stop").at("liquefaction").get<std::string>());
  t.failure_line_tan_phi = r.at("stop").at("failure_line_tan_phi").get<double>();

  const json& n = r.at("numerics");
  t.numerics.timestep_safety = n.at("timestep_safety").get<double>();
  t.numerics.local_damping = n.at("local_damping").get<double>();
  t.numerics.density_scaling = n.at("density_scaling").get<double>();
  t.numerics.output_points = n.at("output_points").get<int>();
  t.numerics.snapshot_gammas = n.at("snapshot_gammas").get<std::vector<double>>();
  t.numerics.snapshot_cycles = n.at("snapshot_cycles").get<std::vector<int>>();
  std::sort(t.numerics.snapshot_gammas.begin(), t.numerics.snapshot_gammas.end());
  std::sort(t.numerics.snapshot_cycles.begin(), t.numerics.snapshot_cycles.end());
  t.numerics.checkpoint_interval_s = n.at("checkpoint_interval_s").get<double>();

  t.spec_json = runner::canonical_json(r);
  t.spec_hash = runner::spec_hash(r);
  t.engine_version = runner::engine_version();
  t.build = std::string(shearlab::version_string());
  validate_test_definition(t);
  return t;
}

json summary_to_json(const TestSummary& s) {
  auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  json n_liq = json::object();
  for (std::size_t c = 0; c < 4; ++c) n_liq[std::string(liquefaction_criterion_names[c])] = opt(s.n_liq[c]);
  const auto& f = s.final_state;
  return json{
      {"test_id", s.test_id},
      {"protocol", s.protocol},
      {"spec_hash", s.spec_hash},
      {"engine_version", s.engine_version},
      {"n_particles", s.n_particles},
      {"steps", s.steps},
      {"wall_time_s", s.wall_time_s},
      {"threads", s.threads},
      {"e0", s.e0},
      {"sigma_z0_kPa", s.sigma_z0_kPa},
      {"csr", opt(s.csr)},
      {"density_scaling", s.density_scaling},
      {"local_damping", s.local_damping},
      {"timestep_s", s.timestep_s},
      {"strain_rate_per_s", s.strain_rate_per_s},
      {"period_s", opt(s.period_s)},
      {"max_inertial_number", s.max_inertial_number},
      {"inertial_limit_exceeded", s.inertial_limit_exceeded},
      {"final",
       {{"gamma", f.gamma}, {"e", f.e}, {"tau_kPa", f.tau_top_kPa}, {"sigma_z_kPa", f.sigma_z_top_kPa},
        {"stress_ratio", s.final_stress_ratio}, {"r_u", f.r_u}}},
      {"peak", {{"stress_ratio", s.peak_stress_ratio}, {"gamma", s.peak_gamma}}},
      {"critical",
       {{"reached", s.critical_reached}, {"stress_ratio", opt(s.critical_stress_ratio)}, {"e", opt(s.critical_e)},
        {"sigma_z_kPa", opt(s.critical_sigma_z_kPa)}}},
      {"n_liq", n_liq},
      {"stop_reason", s.stop_reason},
      {"generation",
       {{"automatic", s.generation_automatic}, {"friction", s.generation_friction},
        {"friction_scale", s.generation_friction_scale}, {"e", s.generation_e},
        {"target_e", s.generation_e0}, {"passes", s.generation_passes}}},
      {"failure_line_tan_phi", s.failure_line_tan_phi},
  };
}

TestSummary run_test_spec(const json& spec, const std::string& source, const std::filesystem::path& out_dir,
                          const SimTestOptions& options) {
  const json resolved = runner::resolve_test_spec(spec, source);
  const TestDefinition t = test_definition_from_json(resolved, source);
  RunOptions run;
  run.out_dir = out_dir;
  run.threads = options.threads;
  run.progress_out = options.quiet ? nullptr : &std::cerr;
  run.terminal = !options.quiet && isatty(STDERR_FILENO);
  // SIGTERM (a worker stopping its jobs, Slurm's scancel) or Ctrl-C: a checkpoint now,
  // not the work since the last one lost.
  run.stop = &runner::install_stop_signal_handlers();
  if (t.psd_is_assumed_default && !options.quiet)
    std::cerr << "note: psd is the assumed decogravel grading (uniform by mass, 1-2 mm); the paper gives it only "
                 "in a figure\n";
  create_out_dir(out_dir);
  const TestSummary summary = run_simple_shear_test(t, run);
  json out = summary_to_json(summary);
  out["psd_assumed"] = t.psd_is_assumed_default;
  engine::io::OutputFile file(out_dir / "summary.json");
  file.write(out.dump(2) + "\n");
  file.commit();
  return summary;
}

}  // namespace shearlab::cli
