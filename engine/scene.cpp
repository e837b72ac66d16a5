#include "engine/scene.h"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/errors.h"
#include "core/format.h"
#include "core/version.h"
#include "engine/io/checkpoint.h"
#include "engine/io/hdf5_file.h"
#include "engine/io/output_file.h"
#include "engine/io/output_folder.h"
#include "engine/io/particle_csv.h"
#include "engine/io/xdmf.h"
#include "engine/particle_digest.h"

namespace shearlab::engine {

namespace {

// No scene may ask for more steps than this (a run of 1e12 steps is years of machine time,
// and a count past 2^64 would not even be representable).
constexpr double kMaxSteps = 1e12;
// Nor more records than this: the series stays in memory until the end.
constexpr double kMaxRecords = 1e6;

// Time series kept in memory and written once at the end (a few hundred rows).
struct Series {
  std::vector<std::string> names{"time_s",
                                 "kinetic_J",
                                 "elastic_J",
                                 "friction_dissipated_J",
                                 "rolling_dissipated_J",
                                 "dashpot_dissipated_J",
                                 "damping_J",
                                 "boundary_work_J",
                                 "body_work_J",
                                 "contacts",
                                 "shear_strain"};
  std::vector<std::vector<double>> columns = std::vector<std::vector<double>>(names.size());
  std::vector<double> stress;  // n x 9, Pa (periodic cells only)
  std::vector<std::vector<double>> wall_position, wall_normal, wall_force, wall_torque;
};

void record(const Simulation& sim, Series& s, io::Hdf5File& h5, const SceneOutput& out, std::size_t index) {
  const EnergyReport e = sim.energy();
  const double row[] = {sim.time(),
                        e.kinetic,
                        e.elastic,
                        e.ledger.friction_dissipated,
                        e.ledger.rolling_dissipated,
                        e.ledger.dashpot_dissipated,
                        e.ledger.damping_dissipated,
                        e.ledger.boundary_work,
                        e.ledger.body_work,
                        static_cast<double>(sim.contact_count()),
                        sim.cell().shear_strain};
  for (std::size_t k = 0; k < s.names.size(); ++k) s.columns[k].push_back(row[k]);
  const PeriodicCell& c = sim.cell();
  if (c.periodic[0] && c.periodic[1] && c.periodic[2]) {
    const Eigen::Matrix3d sig = love_weber_stress(sim, c.volume());
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) s.stress.push_back(sig(a, b));
  }
  s.wall_position.resize(sim.wall_count());
  s.wall_normal.resize(sim.wall_count());
  s.wall_force.resize(sim.wall_count());
  s.wall_torque.resize(sim.wall_count());
  for (std::size_t w = 0; w < sim.wall_count(); ++w) {
    for (int a = 0; a < 3; ++a) {
      s.wall_position[w].push_back(sim.wall(w).point[a]);
      s.wall_normal[w].push_back(sim.wall(w).normal[a]);
      s.wall_force[w].push_back(sim.wall_load(w).force[a]);
      s.wall_torque[w].push_back(sim.wall_load(w).torque[a]);
    }
  }
  if (out.snapshots) {
    char name[32];
    std::snprintf(name, sizeof name, "/frames/%04zu", index);
    const Particles& p = sim.particles();
    const std::size_t n = p.size();
    h5.write(std::string(name) + "/position", p.position.data()->data(), 3 * n, {n, 3});
    h5.write(std::string(name) + "/velocity", p.velocity.data()->data(), 3 * n, {n, 3});
    h5.write(std::string(name) + "/angular_velocity", p.angular_velocity.data()->data(), 3 * n, {n, 3});
    h5.write(std::string(name) + "/rotation", p.rotation.data()->data(), 3 * n, {n, 3});
    h5.set_attribute(name, "time_s", sim.time());
  }
}

void write_series(const Series& s, const Simulation& sim, io::Hdf5File& h5, const std::string& root = "/series") {
  for (std::size_t k = 0; k < s.names.size(); ++k) h5.write(root + "/" + s.names[k], s.columns[k]);
  const std::size_t rows = s.columns[0].size();
  if (!s.stress.empty()) h5.write(root + "/stress_tensor_Pa", s.stress, {rows, 9});
  for (std::size_t w = 0; w < sim.wall_count(); ++w) {
    const std::string g = root + "/walls/" + std::to_string(w);
    h5.write(g + "/position_m", s.wall_position[w], {rows, 3});
    h5.write(g + "/normal", s.wall_normal[w], {rows, 3});
    h5.write(g + "/force_N", s.wall_force[w], {rows, 3});
    h5.write(g + "/torque_N_m", s.wall_torque[w], {rows, 3});
    h5.set_attribute(g, "name", sim.wall(w).name);
  }
}

// The series so far, back from a checkpoint (written there by write_series).
Series read_series(const io::Hdf5File& h5, std::size_t walls, const std::string& root) {
  Series s;
  for (std::size_t k = 0; k < s.names.size(); ++k) h5.read(root + "/" + s.names[k], s.columns[k]);
  if (h5.exists(root + "/stress_tensor_Pa")) h5.read(root + "/stress_tensor_Pa", s.stress);
  s.wall_position.resize(walls);
  s.wall_normal.resize(walls);
  s.wall_force.resize(walls);
  s.wall_torque.resize(walls);
  for (std::size_t w = 0; w < walls; ++w) {
    const std::string g = root + "/walls/" + std::to_string(w);
    h5.read(g + "/position_m", s.wall_position[w]);
    h5.read(g + "/normal", s.wall_normal[w]);
    h5.read(g + "/force_N", s.wall_force[w]);
    h5.read(g + "/torque_N_m", s.wall_torque[w]);
  }
  return s;
}

Simulation fresh_simulation(const Scene& scene) {
  Simulation sim(scene.settings, scene.cell);
  for (const ParticleSpec& p : scene.particles) sim.add_particle(p);
  for (const Wall& w : scene.walls) sim.add_wall(w);
  return sim;
}

void write_series_csv(const Series& s, const Simulation& sim, const std::filesystem::path& path) {
  io::OutputFile file(path);
  std::FILE* f = file.stream();
  for (std::size_t k = 0; k < s.names.size(); ++k) std::fprintf(f, "%s%s", k ? "," : "", s.names[k].c_str());
  for (std::size_t w = 0; w < sim.wall_count(); ++w)
    std::fprintf(f, ",wall%zu_fx_N,wall%zu_fy_N,wall%zu_fz_N", w, w, w);
  std::fprintf(f, "\n");
  for (std::size_t r = 0; r < s.columns[0].size(); ++r) {
    for (std::size_t k = 0; k < s.names.size(); ++k) std::fprintf(f, "%s%.10g", k ? "," : "", s.columns[k][r]);
    for (std::size_t w = 0; w < sim.wall_count(); ++w)
      for (int a = 0; a < 3; ++a) std::fprintf(f, ",%.10g", s.wall_force[w][3 * r + a]);
    std::fprintf(f, "\n");
  }
  file.commit();
}

// scene.xmf: the frames of scene.h5 (one per record), for ParaView.
void write_scene_xdmf(const Series& s, const Simulation& sim, const std::filesystem::path& path) {
  const std::size_t n = sim.particles().size();
  std::vector<XdmfFrame> frames;
  for (std::size_t i = 0; i < s.columns[0].size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%04zu", i);
    const std::string group = std::string("/frames/") + name + "/";
    XdmfFrame f;
    f.name = std::string("frame_") + name;
    f.time_s = s.columns[0][i];
    f.particles = n;
    f.position = group + "position";
    f.attributes = {{"velocity", group + "velocity", 3},
                    {"angular_velocity", group + "angular_velocity", 3},
                    {"rotation", group + "rotation", 3},
                    {"radius", "/particles/radius", 1},
                    {"mu_r", "/particles/mu_r", 1},
                    {"id", "/particles/id", 1, true}};
    frames.push_back(std::move(f));
  }
  write_xdmf(path, "scene.h5", "frames", frames);
}

// A checkpoint continues the run that wrote it: the scene given now must be that one (its
// spec, as stored beside the partial results, its particle count, and the particles read,
// which a particle file holds outside the spec).
void check_same_scene(const Scene& scene, const Simulation& sim, const std::string& partial,
                      const std::string& checkpoint) {
  const io::Hdf5File h5(partial, io::Hdf5File::Mode::read);
  const std::string stored = h5.attribute_string("/", "spec");
  if (stored != scene.spec_text || sim.particles().size() != scene.particles.size())
    throw InputError(checkpoint, "",
                     "was written by a run of another scene (or of this file before it was edited): remove it "
                     "(and scene.h5.partial) to start this scene afresh, or run the scene that wrote it");
  // Partial results written before the digest was kept cannot show their particles unchanged.
  std::string digest;
  try {
    digest = h5.attribute_string("/", "particles_digest");
  } catch (const RuntimeError&) {
  }
  if (digest != particle_digest(scene.particles))
    throw InputError(checkpoint, "",
                     "the particles changed since the checkpoint was written" +
                         (scene.particles_csv.empty() ? std::string()
                                                      : " (the particle file " + scene.particles_csv + ")") +
                         ": remove it (and scene.h5.partial) to start this scene afresh, or restore the particles "
                         "it was written for");
}

// What the fields allow one by one can still combine into a run that cannot be done.
void check_timing(const Scene& scene, const Simulation& sim, double dt, double interval) {
  const std::string& source = scene.source;
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw InputError(source, "numerics.timestep_s",
                     "the timestep these particles and this contact model give is " + std::to_string(dt) +
                         " s: check radius_m, density_kg_m3 and the stiffness");
  if (scene.duration_s < dt)
    throw InputError(source, "duration_s",
                     "must be at least one timestep, " + format_number(dt) +
                         " s (the timestep these particles, this contact model and numerics give), got " +
                         format_number(scene.duration_s));
  const double critical = sim.critical_timestep();
  if (scene.settings.timestep > critical)
    throw InputError(source, "numerics.timestep_s",
                     "must be in (0, " + format_number(critical) +
                         "] s (sqrt(m / k) of the stiffest particle; 0 = automatic), got " +
                         format_number(scene.settings.timestep));
  if (scene.output.interval_s > scene.duration_s)
    throw InputError(source, "output.interval_s",
                     "must be in [0, " + format_number(scene.duration_s) + "] (0 = duration_s / 100; at most "
                         "duration_s), got " + format_number(scene.output.interval_s));
  if (!(scene.duration_s / interval <= kMaxRecords))
    throw InputError(source, "output.interval_s",
                     "gives " + format_number(scene.duration_s / interval) + " records of the run; at most " +
                         format_number(kMaxRecords) + " are allowed (each may hold every particle's state)");
  if (!(scene.duration_s / dt <= kMaxSteps))
    throw InputError(source, "duration_s",
                     "needs " + format_number(scene.duration_s / dt) + " steps of " + format_number(dt) +
                         " s; at most " + format_number(kMaxSteps) + " are allowed");
}

// Spheres whose centres are closer than half the sum of their radii are not a packing to
// start from (coincident centres have no contact normal at all).
void check_overlaps(const Scene& scene, const Simulation& sim) {
  const Particles& p = sim.particles();
  sim.for_each_contact([&](const ContactRecord& c) {
    if (c.with_wall) return;
    const double rsum = p.radius[c.first] + p.radius[c.second];
    if (c.branch.norm() < 0.5 * rsum)
      throw InputError(scene.source, "particles",
                       "particles " + std::to_string(c.first) + " and " + std::to_string(c.second) +
                           " overlap by more than half the sum of their radii (centres " +
                           format_number(c.branch.norm()) + " m apart, radii sum " + format_number(rsum) +
                           " m): the overlap must be below 50 %");
  });
}

}  // namespace

SceneSummary run_scene(const Scene& scene, const std::filesystem::path& out_dir, std::uint64_t stop_after_steps) {
  std::filesystem::create_directories(out_dir);
  io::check_output_folder(out_dir, io::RunKind::scene,
                          {"scene.h5", "scene.h5.partial", "scene.xmf", "checkpoint.h5", "summary.json", "series.csv",
                           "final_particles.csv"},
                          scene.inputs);
  // The run writes scene.h5.partial and renames it scene.h5 when it ends: a run that fails
  // or is stopped leaves the results of the last complete run as they were.
  const std::string partial = (out_dir / "scene.h5.partial").string();
  const std::string checkpoint = (out_dir / "checkpoint.h5").string();
  const bool resumed = std::filesystem::exists(checkpoint);
  if (resumed && !std::filesystem::exists(partial))
    throw InputError(checkpoint, "",
                     "continues a run whose scene.h5.partial is missing: remove the checkpoint to start afresh");
  Simulation sim = resumed ? load_checkpoint(checkpoint) : fresh_simulation(scene);
  if (resumed) check_same_scene(scene, sim, partial, checkpoint);
  const double dt = sim.timestep();
  const double interval = scene.output.interval_s > 0.0 ? scene.output.interval_s : scene.duration_s / 100.0;
  check_timing(scene, sim, dt, interval);
  if (!resumed) {
    try {
      sim.evaluate_contacts();  // the first record shows the contacts the scene starts with
    } catch (const InputError& e) {
      throw e.in(scene.source);  // the engine does not know the file
    }
    check_overlaps(scene, sim);
  }
  const auto total = static_cast<std::uint64_t>(std::ceil(scene.duration_s / dt - 1e-9));
  // Whole intervals, so that a run of duration D with records every D/10 gives 11 rows.
  const auto intervals = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(scene.duration_s / interval)));
  const std::uint64_t every = std::max<std::uint64_t>(1, (total + intervals - 1) / intervals);

  Series series;
  SceneSummary out;
  out.resumed = resumed;
  std::size_t records = 0;
  double wall_s = 0.0;
  {
    io::Hdf5File h5(partial, resumed ? io::Hdf5File::Mode::append : io::Hdf5File::Mode::create);
    h5.set_attribute("/", "name", scene.name);
    h5.set_attribute("/", "engine_version", std::string(version_string()));
    h5.set_attribute("/", "spec", scene.spec_text);
    h5.set_attribute("/", "particles_digest", particle_digest(scene.particles));
    h5.set_attribute("/", "timestep_s", dt);
    h5.set_attribute("/", "density_scaling", scene.settings.density_scaling);
    h5.set_attribute("/", "local_damping", scene.settings.local_damping);
    {
      const Particles& p = sim.particles();
      h5.write("/particles/radius", p.radius);
      h5.write("/particles/mu_r", p.rolling_friction);
      h5.write("/particles/id", p.id.data(), p.id.size());
    }
    const auto start = std::chrono::steady_clock::now();
    if (resumed) {
      const io::Hdf5File cp(checkpoint, io::Hdf5File::Mode::read);
      series = read_series(cp, sim.wall_count(), "/scene_series");
      records = series.columns[0].size();
    } else {
      record(sim, series, h5, scene.output, records++);
    }
    while (sim.step_count() < total) {
      const std::uint64_t n = std::min(every, total - sim.step_count());
      sim.step(n);
      record(sim, series, h5, scene.output, records++);
      if (stop_after_steps > 0 && sim.step_count() >= stop_after_steps && sim.step_count() < total) {
        save_checkpoint(sim, checkpoint);
        io::Hdf5File cp(checkpoint, io::Hdf5File::Mode::append);
        write_series(series, sim, cp, "/scene_series");
        out.interrupted = true;
        break;
      }
    }
    wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_series(series, sim, h5);
  }
  if (!out.interrupted) {
    // The sidecar and CSV files of an earlier run in this folder would no longer match scene.h5.
    if (scene.output.snapshots) {
      write_scene_xdmf(series, sim, out_dir / "scene.xmf");
    } else {
      std::filesystem::remove(out_dir / "scene.xmf");
    }
    if (scene.output.csv) {
      write_series_csv(series, sim, out_dir / "series.csv");
      io::write_particle_csv((out_dir / "final_particles.csv").string(), sim.particles());
    } else {
      std::filesystem::remove(out_dir / "series.csv");
      std::filesystem::remove(out_dir / "final_particles.csv");
    }
    std::filesystem::rename(partial, out_dir / "scene.h5");
    if (resumed) std::filesystem::remove(checkpoint);
  }
  out.steps = sim.step_count();
  out.time_s = sim.time();
  out.timestep_s = dt;
  out.wall_time_s = wall_s;
  out.records = records;
  out.threads = scene.settings.threads > 0 ? scene.settings.threads : omp_get_max_threads();
  out.energy = sim.energy();
  out.contacts = sim.contact_count();
  return out;
}

}  // namespace shearlab::engine
