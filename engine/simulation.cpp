#include "engine/simulation.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "core/errors.h"
#include "engine/attached_particles.h"
#include "engine/contact/law.h"
#include "engine/write_prefetch.h"

namespace shearlab::engine {

void ContactModel::validate(const std::string& source) const {
  auto positive = [&](double v, const char* field) {
    if (!(v > 0.0) || !std::isfinite(v)) throw InputError(source, field, "must be > 0");
  };
  if (stiffness_rule == StiffnessRule::deformability) {
    positive(e_star, "e_star");
    positive(kratio, "kratio");
  } else {
    positive(kn, "kn");
    if (!(ks >= 0.0) || !std::isfinite(ks)) throw InputError(source, "ks", "must be >= 0");
  }
  if (!(friction >= 0.0) || !std::isfinite(friction)) throw InputError(source, "friction", "must be in [0, inf)");
  if (!(normal_damping_ratio >= 0.0 && normal_damping_ratio < 1.0))
    throw InputError(source, "normal_damping_ratio", "must be in [0, 1)");
  if (!(shear_damping_ratio >= 0.0 && shear_damping_ratio < 1.0))
    throw InputError(source, "shear_damping_ratio", "must be in [0, 1)");
  if (!(normal_viscosity >= 0.0) || !std::isfinite(normal_viscosity))
    throw InputError(source, "normal_viscosity", "must be >= 0");
}

void SimulationSettings::validate(const std::string& source) const {
  contact.validate(source + ": contact");
  if (!(timestep >= 0.0) || !std::isfinite(timestep)) throw InputError(source, "timestep", "must be >= 0 (0 = automatic)");
  if (!(timestep_safety > 0.0 && timestep_safety <= 1.0))
    throw InputError(source, "timestep_safety", "must be in (0, 1]");
  if (!(local_damping >= 0.0 && local_damping < 1.0)) throw InputError(source, "local_damping", "must be in [0, 1)");
  if (!gravity.allFinite()) throw InputError(source, "gravity", "must be finite");
  if (!(density_scaling >= 1.0) || !std::isfinite(density_scaling))
    throw InputError(source, "density_scaling", "must be >= 1");
  if (!(skin >= 0.0) || !std::isfinite(skin)) throw InputError(source, "skin", "must be >= 0 (0 = automatic)");
  if (threads < 0) throw InputError(source, "threads", "must be >= 0 (0 = OpenMP default)");
}

Simulation::Simulation(SimulationSettings settings, PeriodicCell cell)
    : settings_(std::move(settings)), cell_(cell), rng_(settings_.seed) {
  settings_.validate();
  cell_.validate();
  dt_ = settings_.timestep;
}

std::size_t Simulation::add_particle(const ParticleSpec& s) {
  const std::string where = "particle " + std::to_string(particles_.size());
  if (!(s.radius > 0.0) || !std::isfinite(s.radius)) throw InputError(where, "radius", "must be > 0");
  if (!(s.density > 0.0) || !std::isfinite(s.density)) throw InputError(where, "density", "must be > 0");
  if (!(s.rolling_friction >= 0.0)) throw InputError(where, "rolling_friction", "must be >= 0");
  if (!(s.sphericity > 0.0 && s.sphericity <= 1.0)) throw InputError(where, "sphericity", "must be in (0, 1]");
  if (!s.position.allFinite() || !s.velocity.allFinite() || !s.angular_velocity.allFinite())
    throw InputError(where, "position/velocity", "must be finite");
  Particles& p = particles_;
  const std::size_t i = p.size();
  p.position.push_back(s.position);
  p.velocity.push_back(s.velocity);
  p.angular_velocity.push_back(s.angular_velocity);
  p.rotation.push_back(Vec3::Zero());
  p.force.push_back(Vec3::Zero());
  p.torque.push_back(Vec3::Zero());
  p.radius.push_back(s.radius);
  p.density.push_back(s.density);
  p.mass.push_back(0.0);
  p.inv_mass.push_back(0.0);
  p.inv_inertia.push_back(0.0);
  p.rolling_friction.push_back(s.rolling_friction);
  p.sphericity.push_back(s.sphericity);
  p.id.push_back(s.id >= 0 ? s.id : static_cast<std::int64_t>(i));
  p.pair_body.emplace_back();
  if (!p.driver_wall.empty()) p.driver_wall.push_back(-1);
  set_radius(i, s.radius);
  return i;
}

void Simulation::set_radius(std::size_t i, double r) {
  Particles& p = particles_;
  p.radius.at(i) = r;
  const double m = settings_.density_scaling * p.density[i] * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  p.mass[i] = m;
  p.inv_mass[i] = 1.0 / m;
  p.inv_inertia[i] = 1.0 / (0.4 * m * r * r);
  p.sync_pair_body(i);
  neighbors_.invalidate();
  if (settings_.timestep <= 0.0) dt_ = 0.0;  // the automatic timestep depends on the sizes
}

void Simulation::attach_to_wall(std::size_t i, std::size_t w) {
  if (i >= particles_.size())
    throw InputError("attach_to_wall", "particle", "no particle " + std::to_string(i));
  if (w >= walls_.size()) throw InputError("attach_to_wall", "wall", "no wall " + std::to_string(w));
  Particles& p = particles_;
  if (p.driver_wall.empty()) p.driver_wall.assign(p.size(), -1);
  p.driver_wall[i] = static_cast<std::int32_t>(w);
  index_attached();
  p.velocity[i] = walls_[w].velocity_at(p.position[i]);
  p.angular_velocity[i] = walls_[w].angular_velocity;
}

void Simulation::index_attached() {
  attached_.clear();
  for (std::size_t i = 0; i < particles_.driver_wall.size(); ++i)
    if (particles_.driver_wall[i] >= 0) attached_.push_back(static_cast<std::uint32_t>(i));
}

void Simulation::set_position(std::size_t i, const Vec3& x) {
  particles_.position.at(i) = x;
  neighbors_.invalidate();
}

std::size_t Simulation::add_wall(const Wall& wall) {
  validate_wall(wall, "wall " + std::to_string(walls_.size()) + (wall.name.empty() ? "" : " (" + wall.name + ")"));
  walls_.push_back(wall);
  wall_loads_.push_back(WallLoad{});
  neighbors_.invalidate();
  if (settings_.timestep <= 0.0) dt_ = 0.0;
  return walls_.size() - 1;
}

void Simulation::set_wall_angular_velocity(std::size_t w, const Vec3& omega, const Vec3& hinge) {
  walls_.at(w).angular_velocity = omega;
  walls_.at(w).hinge = hinge;
}

void Simulation::place_wall(std::size_t w, const Vec3& point, const Vec3& normal, const Vec3& axis_u) {
  Wall moved = walls_.at(w);
  moved.point = point;
  moved.normal = normal;
  moved.axis_u = axis_u;
  validate_wall(moved, "wall " + std::to_string(w));
  walls_[w] = moved;
  neighbors_.invalidate();
}

std::vector<WallContactPoint> Simulation::wall_contact_points(std::size_t w) const {
  std::vector<WallContactPoint> out;
  const WallContactList& wl = neighbors_.wall_contacts();
  for (std::size_t k = 0; k < wl.size(); ++k)
    if (wl.wall[k] == w && (wl.state[k] & kTouching)) out.push_back({wl.particle[k], wl.point[k], -wl.force[k]});
  const Wall& wall = walls_.at(w);
  for (const std::uint32_t i : attached_) {
    if (particles_.driver_wall[i] != static_cast<std::int32_t>(w) || particles_.force[i].squaredNorm() == 0.0) continue;
    const Vec3& x = particles_.position[i];
    out.push_back({i, x - (x - wall.point).dot(wall.normal) * wall.normal, particles_.force[i]});
  }
  return out;
}

void Simulation::set_shear_rate(double gamma_dot) {
  PeriodicCell c = cell_;
  c.shear_rate = gamma_dot;
  c.validate();
  cell_.shear_rate = gamma_dot;
}

void Simulation::scale_box(int axis, double factor) {
  if (axis < 0 || axis > 2 || !(factor > 0.0)) throw InputError("scale_box", "factor", "must be > 0 on axis 0..2");
  const double lo = cell_.lo[axis];
  // Moving the particles with the box strains the contacts: the work of the box on the
  // specimen, what the elastic energy gains (velocities and histories are left as they
  // are). One pass, before the move, gives both energies.
  const Stretch stretch{axis, lo, factor};
  const std::array<double, 2> elastic = neighbors_.built() ? elastic_energies(&stretch) : std::array<double, 2>{};
  cell_.hi[axis] = lo + (cell_.hi[axis] - lo) * factor;
  for (auto& x : particles_.position) x[axis] = lo + (x[axis] - lo) * factor;
  if (axis == 0) cell_.shear_offset *= factor;
  if (neighbors_.built()) {
    double rmax = 0.0;
    for (double r : particles_.radius) rmax = std::max(rmax, r);
    prepare();
    neighbors_.stretch(axis, lo, factor, 2.0 * rmax + skin_);
    ledger_.boundary_work += elastic[1] - elastic[0];
  }
}

void Simulation::set_timestep(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw InputError("set_timestep", "dt", "must be > 0");
  // A given timestep holds: later changes of sizes, walls or contact model no longer put
  // the automatic one back (they did, silently, when only dt_ was set).
  settings_.timestep = dt;
  dt_ = dt;
}

void Simulation::set_local_damping(double alpha) {
  if (!(alpha >= 0.0 && alpha < 1.0)) throw InputError("set_local_damping", "alpha", "must be in [0, 1)");
  settings_.local_damping = alpha;
}

void Simulation::set_contact_model(const ContactModel& m) {
  m.validate();
  settings_.contact = m;
  if (settings_.timestep <= 0.0) dt_ = 0.0;
}

void Simulation::resolve_timestep() const {
  if (dt_ > 0.0) return;
  if (particles_.empty()) throw RuntimeError("the automatic timestep needs at least one particle");
  dt_ = stable_timestep(particles_, settings_.contact, !walls_.empty(), settings_.timestep_safety);
}

double Simulation::critical_timestep() const {
  if (particles_.empty()) throw RuntimeError("the critical timestep needs at least one particle");
  return stable_timestep(particles_, settings_.contact, !walls_.empty(), 1.0);
}

double Simulation::timestep() const {
  resolve_timestep();
  return dt_;
}

void Simulation::prepare() {
  resolve_timestep();
  threads_ = settings_.threads > 0 ? settings_.threads : omp_get_max_threads();
  neighbors_.set_threads(threads_);
  particles_.shrink_to_fit();
  const bool past_caches = particles_.size() >= kPrefetchFrom, tuned = threads_ > 1 && !past_caches;
  if (const int key = 2 * past_caches + tuned; key != prefetch_key_) {
    prefetch_.reset(tuned, past_caches);
    prefetch_key_ = key;
  }
  if (settings_.skin > 0.0) {
    skin_ = settings_.skin;
  } else {
    double rmin = particles_.empty() ? 0.0 : particles_.radius[0];
    for (double r : particles_.radius) rmin = std::min(rmin, r);
    skin_ = 0.4 * rmin;
  }
}

// The threaded pair loop hands over particles in runs that start at multiples of
// kParticleBlock; the motion sums are kept per kMotionChunk particles, never split.
static_assert(kParticleBlock % kMotionChunk == 0);

void Simulation::AdvanceRange::call(void* context, std::size_t begin, std::size_t end) {
  const AdvanceRange& a = *static_cast<const AdvanceRange*>(context);
  Simulation& s = *a.sim;
  advance_particle_range(s.particles_, s.neighbors_.wall_contacts(), *a.motion, s.neighbors_.reference_position(),
                         s.motion_scratch_, begin, end);
}

void Simulation::step(std::uint64_t n) {
  if (n == 0) return;
  prepare();
  MotionSettings motion{dt_, settings_.local_damping, settings_.gravity / settings_.density_scaling};
  for (std::uint64_t s = 0; s < n; ++s) {
    rebuild_if_stale();
    if (cell_.sheared()) {
      // Measured against the offset this step's cell_.advance leaves.
      motion.affine_shear = neighbors_.shear_since_build(cell_, cell_.offset_after(dt_));
      motion.affine_z0 = 0.5 * (cell_.lo.z() + cell_.hi.z());
      motion.step_shear = (cell_.offset_after(dt_) - cell_.shear_offset) / cell_.length().z();
      motion.shear_rate = cell_.shear_rate;
    }
    // Attached particles take their walls' motion (runs without them skip all three calls).
    if (!attached_.empty()) prescribe_attached_velocities(particles_, attached_, walls_);
    // The walls first (they read positions and velocities, not the pair sums): the pair
    // loop then advances each run of particles as soon as its sums are complete, on the
    // thread that summed them (one parallel region per step; the particles stay in that
    // core's cache).
    EnergyIncrement wall_energy;
    if (!walls_.empty())
      wall_energy =
          compute_wall_forces(particles_, walls_, settings_.contact, dt_, neighbors_.wall_contacts(), wall_loads_);
    prepare_motion(motion_scratch_, particles_.size());
    // The write prefetches of the threaded step go with the pair loop's prefetching
    // (prefetch_choice.h): both pay on far cores and cost on near ones.
    motion.prefetch_for_write = threads_ > 1 && prefetch_.prefetch() && write_prefetch_available();
    AdvanceRange advance{this, &motion};
    // (The clock only where the choice is timed: the step does no more than it needs.)
    const auto pairs_start = prefetch_.tuned() ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
    EnergyIncrement e = compute_pair_forces(particles_, cell_, settings_.contact, dt_, neighbors_.pairs(),
                                            neighbors_.gathered_sums(), force_chunks_, threads_,
                                            /*record_pair_forces=*/s + 1 == n, {&AdvanceRange::call, &advance},
                                            prefetch_.prefetch() ? PairPrefetch::on : PairPrefetch::off);
    prefetch_.record(prefetch_.tuned()
                         ? std::chrono::duration<double>(std::chrono::steady_clock::now() - pairs_start).count()
                         : 0.0);
    if (!walls_.empty()) e += wall_energy;
    const MotionIncrement mi = motion_increment(motion_scratch_, particles_.size());
    max_displacement_ = mi.max_displacement;
    max_nonaffine_ = mi.max_nonaffine;
    double max_step = mi.max_step_nonaffine;
    if (!attached_.empty()) {
      e.boundary += load_walls_from_attached(particles_, attached_, walls_, neighbors_.pairs(), wall_loads_, dt_);
      // Attached particles move with their walls, not with the cell: their non-affine
      // part is bounded by the whole displacement plus the affine one at |z - z0| <= Lz / 2.
      const CarriedMotion cm = carry_attached_particles(particles_, attached_, walls_, dt_,
                                                        neighbors_.reference_position(), motion.step_shear,
                                                        motion.affine_z0);
      const double carried = cm.max_displacement;
      max_step = std::max(max_step, cm.max_step_nonaffine);
      max_displacement_ = std::max(max_displacement_, carried);
      max_nonaffine_ =
          std::max(max_nonaffine_, carried + std::abs(motion.affine_shear) * 0.5 * cell_.length().z());
    }
    neighbors_.close_in(max_step, motion.step_shear);
    for (Wall& w : walls_) move_wall(w, dt_);
    cell_.advance(dt_);
    ledger_.friction_dissipated += e.friction;
    ledger_.rolling_dissipated += e.rolling;
    ledger_.dashpot_dissipated += e.dashpot;
    ledger_.boundary_work += e.boundary;
    ledger_.damping_dissipated += mi.damping_dissipated;
    ledger_.body_work += mi.body_work;
    time_ += dt_;
    ++steps_;
  }
  if (!std::isfinite(max_displacement_))
    throw RuntimeError("the simulation blew up (non-finite positions) at step " + std::to_string(steps_) +
                       ": reduce the timestep");
}

void Simulation::rebuild_if_stale() {
  if (!neighbors_.stale(max_nonaffine_, max_displacement_, cell_, walls_, skin_)) return;
  ledger_.boundary_work += neighbors_.build(particles_, cell_, walls_, skin_);  // the remap's work
  max_displacement_ = 0.0;
  max_nonaffine_ = 0.0;
}

void Simulation::evaluate_contacts() {
  prepare();
  rebuild_if_stale();
  if (!walls_.empty())
    compute_wall_forces(particles_, walls_, settings_.contact, 0.0, neighbors_.wall_contacts(), wall_loads_);
  compute_pair_forces(particles_, cell_, settings_.contact, 0.0, neighbors_.pairs(), neighbors_.gathered_sums(),
                      force_chunks_, threads_, /*record_pair_forces=*/true, {}, PairPrefetch::off);
}

EnergyReport Simulation::energy() const {
  EnergyReport r;
  r.ledger = ledger_;
  const Particles& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.attached(i)) continue;  // part of a wall: its motion is prescribed, not an energy store
    r.kinetic += 0.5 * p.mass[i] * p.velocity[i].squaredNorm() +
                 0.5 / p.inv_inertia[i] * p.angular_velocity[i].squaredNorm();
  }
  r.elastic = elastic_energy();
  return r;
}

double Simulation::elastic_energy() const { return elastic_energies(nullptr)[0]; }

std::array<double, 2> Simulation::elastic_energies(const Stretch* stretch) const {
  std::array<double, 2> e{0.0, 0.0};
  const Particles& p = particles_;
  const ContactModel& m = settings_.contact;
  // The overlaps' energies now and, with a stretch, at the stretched positions (the
  // histories are the same in both, so only the normal springs differ).
  auto add = [&](const contact::Params& prm, double reach, const Vec3& d, const contact::History& h, auto overlap_at) {
    e[0] += contact::elastic_energy(prm, std::max(0.0, reach - overlap_at(d)), h);
    if (!stretch) return;
    Vec3 ds = d;
    ds[stretch->axis] *= stretch->factor;
    e[1] += contact::elastic_energy(prm, std::max(0.0, reach - overlap_at(ds)), h);
  };
  const PairList& pl = neighbors_.pairs();
  for (std::size_t k = 0; k < pl.size(); ++k) {
    if (!(pl.state[k] & kTouching)) continue;
    const std::uint32_t i = pl.first[k], j = pl.second[k];
    // Branch vector: the stretch scales its component along the axis (positions and the
    // image's shift alike).
    const Vec3 d = p.position[j] + cell_.image_shift(pl.image[k]) - p.position[i];
    add(ball_ball_params(m, p.radius[i], p.radius[j], p.mass[i], p.mass[j], p.rolling_friction[i],
                         p.rolling_friction[j]),
        p.radius[i] + p.radius[j], d, pl.history[k], [](const Vec3& b) { return b.norm(); });
  }
  const WallContactList& wl = neighbors_.wall_contacts();
  for (std::size_t k = 0; k < wl.size(); ++k) {
    if (!(wl.state[k] & kTouching)) continue;
    const std::uint32_t i = wl.particle[k];
    const Wall& w = walls_[wl.wall[k]];
    // The particle's offset from the stretch's origin: the stretch scales it, not the wall.
    Vec3 origin = p.position[i];
    if (stretch) origin[stretch->axis] = stretch->lo;
    add(ball_wall_params(m, p.radius[i], p.mass[i], p.rolling_friction[i], w.friction, w.rolling_friction),
        p.radius[i], p.position[i] - origin, wl.history[k],
        [&](const Vec3& u) { return wall_gap(w, origin + u).gap; });
  }
  if (!stretch) e[1] = e[0];
  return e;
}

ContactRecord Simulation::pair_record(std::size_t k) const {
  const PairList& pl = neighbors_.pairs();
  const Particles& p = particles_;
  ContactRecord c;
  c.first = pl.first[k];
  c.second = pl.second[k];
  c.force = pl.force[k];
  c.branch = p.position[c.second] + cell_.image_shift(pl.image[k]) - p.position[c.first];
  const double dist = c.branch.norm();
  const Vec3 n = c.branch / dist;
  const double overlap = p.radius[c.first] + p.radius[c.second] - dist;
  c.point = p.position[c.first] + (p.radius[c.first] - 0.5 * overlap) * n;
  c.normal_force = std::max(0.0, c.force.dot(n));
  c.sliding = pl.state[k] & kSliding;
  c.rolling_slip = pl.state[k] & kRollingSlip;
  return c;
}

std::optional<ContactRecord> Simulation::attached_pair_record(std::size_t k) const {
  const PairList& pl = neighbors_.pairs();
  const bool first_attached = particles_.attached(pl.first[k]);
  const bool second_attached = particles_.attached(pl.second[k]);
  if (first_attached && second_attached) return std::nullopt;
  ContactRecord c = pair_record(k);
  if (!first_attached && !second_attached) return c;
  // As wall_record: `first` the free particle, the force on the wall (on the attached
  // particle), the branch from the free centre to the contact point (along the centre line,
  // which holds through a periodic image too).
  const std::uint32_t free = first_attached ? c.second : c.first;
  const std::uint32_t glued = first_attached ? c.first : c.second;
  const double dist = c.branch.norm();
  const double overlap = particles_.radius[c.first] + particles_.radius[c.second] - dist;
  const double lever = particles_.radius[free] - 0.5 * overlap;
  c.branch *= (first_attached ? -lever : lever) / dist;
  if (first_attached) c.force = -c.force;
  c.first = free;
  c.second = static_cast<std::uint32_t>(particles_.driver_wall[glued]);
  c.with_wall = true;
  return c;
}

ContactRecord Simulation::wall_record(std::size_t k) const {
  const WallContactList& wl = neighbors_.wall_contacts();
  ContactRecord c;
  c.first = wl.particle[k];
  c.second = wl.wall[k];
  c.with_wall = true;
  c.force = -wl.force[k];
  c.point = wl.point[k];
  c.branch = c.point - particles_.position[c.first];
  // Along the line from the centre to the wall (the face normal, or towards an edge).
  c.normal_force = std::max(0.0, c.force.dot(wall_gap(walls_[c.second], particles_.position[c.first]).normal));
  c.sliding = wl.state[k] & kSliding;
  c.rolling_slip = wl.state[k] & kRollingSlip;
  return c;
}

std::vector<ContactRecord> Simulation::contacts() const {
  std::vector<ContactRecord> out;
  for_each_contact([&](const ContactRecord& c) { out.push_back(c); });
  return out;
}

std::size_t Simulation::contact_count() const {
  std::size_t n = 0;
  for (std::uint8_t s : neighbors_.pairs().state) n += (s & kTouching) ? 1 : 0;
  for (std::uint8_t s : neighbors_.wall_contacts().state) n += (s & kTouching) ? 1 : 0;
  return n;
}

std::size_t Simulation::memory_bytes() const {
  const Particles& p = particles_;
  std::size_t b = capacity_bytes(p.position) + capacity_bytes(p.velocity) +
                  capacity_bytes(p.angular_velocity) + capacity_bytes(p.rotation) +
                  capacity_bytes(p.force) + capacity_bytes(p.torque) + capacity_bytes(p.radius) +
                  capacity_bytes(p.density) + capacity_bytes(p.mass) + capacity_bytes(p.inv_mass) +
                  capacity_bytes(p.inv_inertia) + capacity_bytes(p.rolling_friction) +
                  capacity_bytes(p.sphericity) + capacity_bytes(p.id) + capacity_bytes(p.pair_body) +
                  capacity_bytes(p.driver_wall) + capacity_bytes(attached_);
  b += neighbors_.memory_bytes();
  b += capacity_bytes(force_chunks_) + capacity_bytes(motion_scratch_.chunks);
  return b;
}

Eigen::Matrix3d love_weber_stress(const Simulation& sim, double volume, bool include_walls) {
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  sim.for_each_contact([&](const ContactRecord& c) {
    if (c.with_wall && !include_walls) return;
    s += c.force * c.branch.transpose();
  });
  return s / volume;
}

}  // namespace shearlab::engine
