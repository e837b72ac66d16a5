#include "engine/io/checkpoint.h"

#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <sstream>
#include <utility>

#include "core/errors.h"
#include "engine/io/hdf5_file.h"

namespace shearlab::engine {

namespace {

constexpr std::int64_t kFormat = 2;  // 2: the non-affine displacement and the list's largest cutoff

template <class A>
void put_vec3(io::Hdf5File& f, const std::string& path, const std::vector<Vec3, A>& v) {
  f.write(path, v.empty() ? nullptr : v.data()->data(), 3 * v.size(), {v.size(), 3});
}
template <class A>
void get_vec3(const io::Hdf5File& f, const std::string& path, std::vector<Vec3, A>& v) {
  std::vector<double> raw;
  f.read(path, raw);
  v.resize(raw.size() / 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = Vec3(raw[3 * i], raw[3 * i + 1], raw[3 * i + 2]);
}
template <class A>
void put_history(io::Hdf5File& f, const std::string& path, const std::vector<contact::History, A>& h) {
  std::vector<double> raw(6 * h.size());
  for (std::size_t k = 0; k < h.size(); ++k)
    for (int a = 0; a < 3; ++a) {
      raw[6 * k + a] = h[k].shear_force[a];
      raw[6 * k + 3 + a] = h[k].rolling_moment[a];
    }
  f.write(path, raw, {h.size(), 6});
}
template <class A>
void get_history(const io::Hdf5File& f, const std::string& path, std::vector<contact::History, A>& h) {
  std::vector<double> raw;
  f.read(path, raw);
  h.resize(raw.size() / 6);
  for (std::size_t k = 0; k < h.size(); ++k)
    for (int a = 0; a < 3; ++a) {
      h[k].shear_force[a] = raw[6 * k + a];
      h[k].rolling_moment[a] = raw[6 * k + 3 + a];
    }
}
template <class A>
void put_images(io::Hdf5File& f, const std::string& path, const std::vector<Image, A>& im) {
  std::vector<std::int8_t> raw(3 * im.size());
  for (std::size_t k = 0; k < im.size(); ++k)
    for (int a = 0; a < 3; ++a) raw[3 * k + a] = im[k][a];
  f.write(path, raw.data(), raw.size(), {im.size(), 3});
}
template <class A>
void get_images(const io::Hdf5File& f, const std::string& path, std::vector<Image, A>& im) {
  std::vector<std::int8_t> raw;
  f.read(path, raw);
  im.resize(raw.size() / 3);
  for (std::size_t k = 0; k < im.size(); ++k)
    for (int a = 0; a < 3; ++a) im[k][a] = raw[3 * k + a];
}
template <class A>
void put_d(io::Hdf5File& f, const std::string& path, const std::vector<double, A>& v) {
  f.write(path, v.data(), v.size());
}

// A record of `least` values or more (the fields read from it by position).
std::vector<double> get_d(const io::Hdf5File& f, const std::string& path, std::size_t least = 0) {
  std::vector<double> v;
  f.read(path, v);
  if (v.size() < least)
    throw InputError(f.path(), path,
                     "must hold at least " + std::to_string(least) + " values, holds " + std::to_string(v.size()));
  return v;
}

// The step indexes these arrays by particle or by contact: a file whose arrays disagree
// (cut short, or edited by hand) would be read out of bounds, so it is refused whole.
void expect_entries(const io::Hdf5File& f, const std::string& field, std::size_t held, std::size_t expected,
                    const char* per) {
  if (held != expected)
    throw InputError(f.path(), field,
                     "must hold " + std::to_string(expected) + " entries, one per " + per + "; holds " +
                         std::to_string(held));
}
using Lengths = std::initializer_list<std::pair<const char*, std::size_t>>;  // dataset, entries held
void expect_entries(const io::Hdf5File& f, Lengths fields, std::size_t expected, const char* per) {
  for (const auto& [field, held] : fields) expect_entries(f, field, held, expected, per);
}
template <class T, class A>
void expect_below(const io::Hdf5File& f, const std::string& field, const std::vector<T, A>& v, std::size_t bound,
                  const char* what) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (static_cast<std::size_t>(v[k]) >= bound)
      throw InputError(f.path(), field,
                       "entry " + std::to_string(k) + " is " + std::to_string(v[k]) + ": must name a " + what +
                           " in [0, " + std::to_string(bound) + ")");
}
// Offsets per particle into a list of `entries`: one more than `particles` where the lists
// are built; lists not built (kept from before a change of the particles, for the history
// the next build carries over) have as many as the particles had then.
template <class A>
void expect_offsets(const io::Hdf5File& f, const std::string& field, const std::vector<std::uint32_t, A>& off,
                    bool built, std::size_t particles, std::size_t entries) {
  if (!built && off.empty() && entries == 0) return;  // never built
  if (built || off.empty())
    expect_entries(f, field, off.size(), (built ? particles : 0) + 1, "particle and one more (offsets)");
  bool ok = off.front() == 0 && off.back() == entries;
  for (std::size_t i = 0; ok && i + 1 < off.size(); ++i) ok = off[i] <= off[i + 1];
  if (!ok)
    throw InputError(f.path(), field,
                     "must rise from 0 to the number of entries (" + std::to_string(entries) + ")");
}
Vec3 vec_of(const std::vector<double>& v, std::size_t at = 0) { return {v[at], v[at + 1], v[at + 2]}; }

}  // namespace

void save_checkpoint(const Simulation& sim, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    io::Hdf5File f(tmp, io::Hdf5File::Mode::create);
    f.set_attribute("/", "format", kFormat);
    f.set_attribute("/", "kind", std::string("shearlab engine checkpoint"));
    // Settings.
    const SimulationSettings& s = sim.settings_;
    const ContactModel& m = s.contact;
    f.write("/settings/contact", std::vector<double>{static_cast<double>(m.stiffness_rule), m.e_star, m.kratio, m.kn,
                                                      m.ks, m.friction, m.normal_damping_ratio, m.shear_damping_ratio,
                                                      m.normal_viscosity, m.rolling_resistance ? 1.0 : 0.0,
                                                      static_cast<double>(m.rolling_mixing), m.no_tension ? 1.0 : 0.0});
    f.write("/settings/numerics",
            std::vector<double>{s.timestep, s.timestep_safety, s.local_damping, s.gravity.x(), s.gravity.y(),
                                s.gravity.z(), s.density_scaling, s.skin, static_cast<double>(s.threads)});
    f.set_attribute("/settings", "seed", static_cast<std::int64_t>(s.seed));
    // Cell.
    const PeriodicCell& c = sim.cell_;
    f.write("/cell/box", std::vector<double>{c.lo.x(), c.lo.y(), c.lo.z(), c.hi.x(), c.hi.y(), c.hi.z(),
                                             c.periodic[0] ? 1.0 : 0.0, c.periodic[1] ? 1.0 : 0.0,
                                             c.periodic[2] ? 1.0 : 0.0, c.shear_rate, c.shear_offset,
                                             c.shear_strain});
    // Clock and ledger.
    const EnergyLedger& l = sim.ledger_;
    f.write("/state/scalars", std::vector<double>{sim.dt_, sim.skin_, sim.time_, sim.max_displacement_,
                                                  l.friction_dissipated, l.rolling_dissipated, l.dashpot_dissipated,
                                                  l.damping_dissipated, l.boundary_work, l.body_work,
                                                  sim.max_nonaffine_});
    f.set_attribute("/state", "steps", static_cast<std::int64_t>(sim.steps_));
    std::ostringstream rng;
    rng << sim.rng_;
    f.set_attribute("/state", "rng", rng.str());
    // Particles.
    const Particles& p = sim.particles_;
    put_vec3(f, "/particles/position", p.position);
    put_vec3(f, "/particles/velocity", p.velocity);
    put_vec3(f, "/particles/angular_velocity", p.angular_velocity);
    put_vec3(f, "/particles/rotation", p.rotation);
    put_vec3(f, "/particles/force", p.force);
    put_vec3(f, "/particles/torque", p.torque);
    put_d(f, "/particles/radius", p.radius);
    put_d(f, "/particles/density", p.density);
    put_d(f, "/particles/mass", p.mass);
    put_d(f, "/particles/inv_mass", p.inv_mass);
    put_d(f, "/particles/inv_inertia", p.inv_inertia);
    put_d(f, "/particles/rolling_friction", p.rolling_friction);
    put_d(f, "/particles/sphericity", p.sphericity);
    f.write("/particles/id", p.id.data(), p.id.size());
    // Only when some particle is attached: files of runs without stay as they were.
    if (!p.driver_wall.empty()) {
      const std::vector<std::int64_t> driver(p.driver_wall.begin(), p.driver_wall.end());
      f.write("/particles/driver_wall", driver.data(), driver.size());
    }
    // Walls.
    f.set_attribute("/walls", "count", static_cast<std::int64_t>(sim.walls_.size()));
    for (std::size_t w = 0; w < sim.walls_.size(); ++w) {
      const Wall& x = sim.walls_[w];
      const WallLoad& ld = sim.wall_loads_[w];
      const std::string g = "/walls/" + std::to_string(w);
      f.write(g + "/data", std::vector<double>{x.point.x(), x.point.y(), x.point.z(), x.normal.x(), x.normal.y(),
                                               x.normal.z(), x.axis_u.x(), x.axis_u.y(), x.axis_u.z(), x.half_u,
                                               x.half_v, x.friction, x.rolling_friction, x.velocity.x(),
                                               x.velocity.y(), x.velocity.z(), x.angular_velocity.x(),
                                               x.angular_velocity.y(), x.angular_velocity.z(), x.hinge.x(),
                                               x.hinge.y(), x.hinge.z(), ld.force.x(), ld.force.y(), ld.force.z(),
                                               ld.torque.x(), ld.torque.y(), ld.torque.z(),
                                               static_cast<double>(ld.contacts)});
      f.set_attribute(g, "name", x.name);
    }
    // Neighbour state and contact lists.
    const NeighborList::State ns = sim.neighbors_.state();
    f.set_attribute("/neighbors", "built", static_cast<std::int64_t>(sim.neighbors_.built() ? 1 : 0));
    f.set_attribute("/neighbors", "builds", static_cast<std::int64_t>(ns.builds));
    put_vec3(f, "/neighbors/reference", ns.reference);
    f.write("/neighbors/scalars", std::vector<double>{ns.reference_offset, ns.affine_slack, ns.max_cutoff});
    put_vec3(f, "/neighbors/wall_reference_point", ns.wall_reference_point);
    put_vec3(f, "/neighbors/wall_reference_normal", ns.wall_reference_normal);
    put_d(f, "/neighbors/wall_reach", ns.wall_reach);
    const PairList& pl = sim.neighbors_.pairs();
    f.write("/neighbors/pairs/first", pl.first.data(), pl.first.size());
    f.write("/neighbors/pairs/second", pl.second.data(), pl.second.size());
    put_images(f, "/neighbors/pairs/image", pl.image);
    put_history(f, "/neighbors/pairs/history", pl.history);
    f.write("/neighbors/pairs/state", pl.state.data(), pl.state.size());
    f.write("/neighbors/pairs/force", pl.force.empty() ? nullptr : pl.force.data()->data(), 3 * pl.force.size(),
            {pl.force.size(), 3});
    f.write("/neighbors/pairs/first_offset", pl.first_offset.data(), pl.first_offset.size());
    const WallContactList& wl = sim.neighbors_.wall_contacts();
    f.write("/neighbors/walls/particle", wl.particle.data(), wl.particle.size());
    f.write("/neighbors/walls/wall", wl.wall.data(), wl.wall.size());
    put_history(f, "/neighbors/walls/history", wl.history);
    f.write("/neighbors/walls/state", wl.state.data(), wl.state.size());
    put_vec3(f, "/neighbors/walls/force", wl.force);
    put_vec3(f, "/neighbors/walls/torque", wl.torque);
    put_vec3(f, "/neighbors/walls/point", wl.point);
    f.write("/neighbors/walls/particle_offset", wl.particle_offset.data(), wl.particle_offset.size());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw RuntimeError("cannot move checkpoint into place at " + path + ": " + ec.message());
}

Simulation load_checkpoint(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "", "no such checkpoint");
  io::Hdf5File f(path, io::Hdf5File::Mode::read);
  if (const std::int64_t format = f.attribute_int("/", "format"); format != kFormat)
    throw InputError(path, "format",
                     "checkpoint format " + std::to_string(format) + " is not this version's (" +
                         std::to_string(kFormat) + "): written by another shearlab version, start the run afresh");
  SimulationSettings s;
  const auto cm = get_d(f, "/settings/contact", 12);
  ContactModel& m = s.contact;
  m.stiffness_rule = static_cast<StiffnessRule>(static_cast<int>(cm[0]));
  m.e_star = cm[1];
  m.kratio = cm[2];
  m.kn = cm[3];
  m.ks = cm[4];
  m.friction = cm[5];
  m.normal_damping_ratio = cm[6];
  m.shear_damping_ratio = cm[7];
  m.normal_viscosity = cm[8];
  m.rolling_resistance = cm[9] != 0.0;
  m.rolling_mixing = static_cast<RollingMixing>(static_cast<int>(cm[10]));
  m.no_tension = cm[11] != 0.0;
  const auto nu = get_d(f, "/settings/numerics", 9);
  s.timestep = nu[0];
  s.timestep_safety = nu[1];
  s.local_damping = nu[2];
  s.gravity = vec_of(nu, 3);
  s.density_scaling = nu[6];
  s.skin = nu[7];
  s.threads = static_cast<int>(nu[8]);
  s.seed = static_cast<std::uint64_t>(f.attribute_int("/settings", "seed"));
  const auto box = get_d(f, "/cell/box", 12);
  PeriodicCell c;
  c.lo = vec_of(box, 0);
  c.hi = vec_of(box, 3);
  c.periodic = {box[6] != 0.0, box[7] != 0.0, box[8] != 0.0};
  c.shear_rate = box[9];
  c.shear_offset = box[10];
  c.shear_strain = box[11];
  Simulation sim(s, c);

  const auto sc = get_d(f, "/state/scalars", 11);
  sim.dt_ = sc[0];
  sim.skin_ = sc[1];
  sim.time_ = sc[2];
  sim.max_displacement_ = sc[3];
  sim.ledger_ = {sc[4], sc[5], sc[6], sc[7], sc[8], sc[9]};
  sim.max_nonaffine_ = sc[10];
  sim.steps_ = static_cast<std::uint64_t>(f.attribute_int("/state", "steps"));
  std::istringstream rng(f.attribute_string("/state", "rng"));
  rng >> sim.rng_;

  Particles& p = sim.particles_;
  get_vec3(f, "/particles/position", p.position);
  get_vec3(f, "/particles/velocity", p.velocity);
  get_vec3(f, "/particles/angular_velocity", p.angular_velocity);
  get_vec3(f, "/particles/rotation", p.rotation);
  get_vec3(f, "/particles/force", p.force);
  get_vec3(f, "/particles/torque", p.torque);
  f.read("/particles/radius", p.radius);
  f.read("/particles/density", p.density);
  f.read("/particles/mass", p.mass);
  f.read("/particles/inv_mass", p.inv_mass);
  f.read("/particles/inv_inertia", p.inv_inertia);
  f.read("/particles/rolling_friction", p.rolling_friction);
  f.read("/particles/sphericity", p.sphericity);
  f.read("/particles/id", p.id);
  const std::size_t n = p.radius.size();
  expect_entries(f, {{"/particles/position", p.position.size()},
                     {"/particles/velocity", p.velocity.size()},
                     {"/particles/angular_velocity", p.angular_velocity.size()},
                     {"/particles/rotation", p.rotation.size()},
                     {"/particles/force", p.force.size()},
                     {"/particles/torque", p.torque.size()},
                     {"/particles/density", p.density.size()},
                     {"/particles/mass", p.mass.size()},
                     {"/particles/inv_mass", p.inv_mass.size()},
                     {"/particles/inv_inertia", p.inv_inertia.size()},
                     {"/particles/rolling_friction", p.rolling_friction.size()},
                     {"/particles/sphericity", p.sphericity.size()},
                     {"/particles/id", p.id.size()}},
                 n, "particle (as many as /particles/radius)");
  p.sync_pair_body();
  // Absent in files written before particles could be attached to walls (and in runs with none).
  if (f.exists("/particles/driver_wall")) {
    std::vector<std::int64_t> driver;
    f.read("/particles/driver_wall", driver);
    p.driver_wall.assign(driver.begin(), driver.end());
  }

  const auto nwalls = static_cast<std::size_t>(f.attribute_int("/walls", "count"));
  for (std::size_t w = 0; w < nwalls; ++w) {
    const std::string g = "/walls/" + std::to_string(w);
    const auto d = get_d(f, g + "/data", 29);
    Wall x;
    x.point = vec_of(d, 0);
    x.normal = vec_of(d, 3);
    x.axis_u = vec_of(d, 6);
    x.half_u = d[9];
    x.half_v = d[10];
    x.friction = d[11];
    x.rolling_friction = d[12];
    x.velocity = vec_of(d, 13);
    x.angular_velocity = vec_of(d, 16);
    x.hinge = vec_of(d, 19);
    x.name = f.attribute_string(g, "name");
    WallLoad ld;
    ld.force = vec_of(d, 22);
    ld.torque = vec_of(d, 25);
    ld.contacts = static_cast<std::size_t>(d[28]);
    sim.walls_.push_back(x);
    sim.wall_loads_.push_back(ld);
  }

  // Lists that are not built (a change since the last step asked for a rebuild) still hold
  // the history the next build carries over: restored too, so that the restarted run
  // carries what the uninterrupted one does.
  const bool built = f.attribute_int("/neighbors", "built") != 0;
  if (built || f.exists("/neighbors/pairs/first")) {
    NeighborList::State ns;
    ns.builds = static_cast<std::uint64_t>(f.attribute_int("/neighbors", "builds"));
    get_vec3(f, "/neighbors/reference", ns.reference);
    const auto nsc = get_d(f, "/neighbors/scalars", 3);
    ns.reference_offset = nsc[0];
    ns.affine_slack = nsc[1];
    ns.max_cutoff = nsc[2];
    get_vec3(f, "/neighbors/wall_reference_point", ns.wall_reference_point);
    get_vec3(f, "/neighbors/wall_reference_normal", ns.wall_reference_normal);
    f.read("/neighbors/wall_reach", ns.wall_reach);
    PairList pl;
    f.read("/neighbors/pairs/first", pl.first);
    f.read("/neighbors/pairs/second", pl.second);
    get_images(f, "/neighbors/pairs/image", pl.image);
    get_history(f, "/neighbors/pairs/history", pl.history);
    f.read("/neighbors/pairs/state", pl.state);
    {
      // Checkpoints before the per-pair torques became optional kept force and both
      // torques per pair ("load", 9 values); only the force is state worth reading.
      std::vector<double> raw;
      const bool old_layout = !f.exists("/neighbors/pairs/force");
      f.read(old_layout ? "/neighbors/pairs/load" : "/neighbors/pairs/force", raw);
      const std::size_t stride = old_layout ? 9 : 3;
      pl.force.resize(raw.size() / stride);
      for (std::size_t k = 0; k < pl.force.size(); ++k) pl.force[k] = vec_of(raw, stride * k);
    }
    f.read("/neighbors/pairs/first_offset", pl.first_offset);
    if (built) expect_entries(f, "/neighbors/reference", ns.reference.size(), n, "particle");
    const std::size_t np = pl.first.size();
    expect_entries(f, {{"/neighbors/pairs/second", pl.second.size()},
                       {"/neighbors/pairs/image", pl.image.size()},
                       {"/neighbors/pairs/history", pl.history.size()},
                       {"/neighbors/pairs/state", pl.state.size()},
                       {"/neighbors/pairs/force", pl.force.size()}},
                   np, "pair (as many as /neighbors/pairs/first)");
    if (built) {
      expect_below(f, "/neighbors/pairs/first", pl.first, n, "particle");
      expect_below(f, "/neighbors/pairs/second", pl.second, n, "particle");
    }
    expect_offsets(f, "/neighbors/pairs/first_offset", pl.first_offset, built, n, np);
    WallContactList wl;
    f.read("/neighbors/walls/particle", wl.particle);
    f.read("/neighbors/walls/wall", wl.wall);
    get_history(f, "/neighbors/walls/history", wl.history);
    f.read("/neighbors/walls/state", wl.state);
    get_vec3(f, "/neighbors/walls/force", wl.force);
    get_vec3(f, "/neighbors/walls/torque", wl.torque);
    get_vec3(f, "/neighbors/walls/point", wl.point);
    f.read("/neighbors/walls/particle_offset", wl.particle_offset);
    const std::size_t nw = wl.particle.size();
    expect_entries(f, {{"/neighbors/walls/wall", wl.wall.size()},
                       {"/neighbors/walls/history", wl.history.size()},
                       {"/neighbors/walls/state", wl.state.size()},
                       {"/neighbors/walls/force", wl.force.size()},
                       {"/neighbors/walls/torque", wl.torque.size()},
                       {"/neighbors/walls/point", wl.point.size()}},
                   nw, "ball-wall candidate (as many as /neighbors/walls/particle)");
    expect_offsets(f, "/neighbors/walls/particle_offset", wl.particle_offset, built, n, nw);
    if (built) {
      expect_below(f, "/neighbors/walls/particle", wl.particle, n, "particle");
      expect_below(f, "/neighbors/walls/wall", wl.wall, sim.walls_.size(), "wall");
      expect_entries(f, {{"/neighbors/wall_reference_point", ns.wall_reference_point.size()},
                         {"/neighbors/wall_reference_normal", ns.wall_reference_normal.size()},
                         {"/neighbors/wall_reach", ns.wall_reach.size()}},
                     sim.walls_.size(), "wall");
    }
    sim.neighbors_.restore(ns, std::move(pl), std::move(wl), built);
  }
  for (const std::int32_t w : sim.particles_.driver_wall)
    if (w >= static_cast<std::int32_t>(sim.walls_.size()))
      throw InputError(path, "/particles/driver_wall", "names a wall the checkpoint does not have");
  if (!sim.particles_.driver_wall.empty() && sim.particles_.driver_wall.size() != sim.particles_.size())
    throw InputError(path, "/particles/driver_wall", "must hold one entry per particle");
  sim.index_attached();
  return sim;
}

}  // namespace shearlab::engine
