#pragma once
// One DEM run: owns the state (particles, walls, cell, contact lists) and steps it. The
// physics lives elsewhere: contact/ (law), forces (loop), neighbors (detection),
// integrator (motion), walls, cell. This class only sequences them.
#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "engine/cell.h"
#include "engine/contact/model.h"
#include "engine/energy.h"
#include "engine/forces.h"
#include "engine/integrator.h"
#include "engine/neighbors.h"
#include "engine/prefetch_choice.h"
#include "engine/particles.h"
#include "engine/walls.h"

namespace shearlab::engine {

struct SimulationSettings {
  ContactModel contact;
  double timestep = 0.0;          // s; 0 = automatic (stable_timestep with the safety below)
  double timestep_safety = 0.2;   // (0, 1]
  double local_damping = 0.7;     // alpha in [0, 1); physics.md section 2
  Vec3 gravity = Vec3::Zero();    // m/s^2
  double density_scaling = 1.0;   // >= 1, multiplies every mass and inertia; recorded
  double skin = 0.0;              // m, Verlet skin; 0 = 0.4 * smallest radius
  int threads = 1;                // OpenMP threads; 0 = the OpenMP default. One by default: on
                                  // shared cores spinning barriers can cost 10x (docs/performance.md)
  std::uint64_t seed = 1;         // seeds rng() (used by callers, saved in checkpoints)

  void validate(const std::string& source = "simulation settings") const;
};

// One contact for stress and fabric measurements (Love-Weber):
//   sigma = (1/V) sum_c force_c (outer) branch_c, compression positive.
// A contact with a particle attached to a wall is the wall's: it comes as a wall contact
// (with_wall, `second` = that wall, branch to the contact point), and one between two
// attached particles is not reported (it is inside the walls).
struct ContactRecord {
  std::uint32_t first = 0;     // particle index
  std::uint32_t second = 0;    // particle index, or wall index when with_wall
  bool with_wall = false;
  Vec3 force = Vec3::Zero();   // on `second` (the particle `first` feels the opposite), N
  Vec3 branch = Vec3::Zero();  // first's centre -> second's centre (image), or -> contact point on the wall
  Vec3 point = Vec3::Zero();   // contact point, m
  double normal_force = 0.0;   // N, >= 0
  bool sliding = false;        // |Fs| = mu Fn
  bool rolling_slip = false;   // |M| = mu_r Fn R_bar
};

// One particle touching a wall, as the wall feels it.
struct WallContactPoint {
  std::uint32_t particle = 0;
  Vec3 point = Vec3::Zero();  // on the wall plane, m
  Vec3 force = Vec3::Zero();  // on the wall, N
};

class Simulation {
 public:
  explicit Simulation(SimulationSettings settings, PeriodicCell cell = {});

  // --- building the scene (any time; the neighbour list is rebuilt on the next step)
  std::size_t add_particle(const ParticleSpec& spec);
  std::size_t add_wall(const Wall& wall);

  // --- particles (indices are stable for the whole run)
  const Particles& particles() const { return particles_; }
  std::size_t particle_count() const { return particles_.size(); }
  void set_velocity(std::size_t i, const Vec3& v) { particles_.velocity.at(i) = v; }
  void set_angular_velocity(std::size_t i, const Vec3& w) { particles_.angular_velocity.at(i) = w; }
  void set_position(std::size_t i, const Vec3& x);  // forces a neighbour rebuild
  void set_radius(std::size_t i, double r);         // radius growth; mass follows; rebuild
  void set_rolling_friction(std::size_t i, double mu_r) {
    particles_.rolling_friction.at(i) = mu_r;
    particles_.sync_pair_body(i);
  }
  // Attaches particle i to wall w for good (a grain glued to a plate): from the next step it
  // moves rigidly with the wall and its loads are the wall's (engine/attached_particles.h).
  void attach_to_wall(std::size_t i, std::size_t w);
  bool attached(std::size_t i) const { return particles_.attached(i); }
  // The attached particles, ascending; free ones are particle_count() - this many.
  const std::vector<std::uint32_t>& attached_particles() const { return attached_; }

  // --- walls
  std::size_t wall_count() const { return walls_.size(); }
  const Wall& wall(std::size_t w) const { return walls_.at(w); }
  void set_wall_velocity(std::size_t w, const Vec3& v) { walls_.at(w).velocity = v; }
  // Rotation about an axis through `hinge` (the hinge then moves with the wall's velocity).
  void set_wall_angular_velocity(std::size_t w, const Vec3& omega, const Vec3& hinge);
  void set_wall_angular_velocity(std::size_t w, const Vec3& omega) { walls_.at(w).angular_velocity = omega; }
  void set_wall_friction(std::size_t w, double mu) { walls_.at(w).friction = mu; }
  // Moves a wall without it doing work (set-up only): forces a neighbour rebuild.
  void place_wall(std::size_t w, const Vec3& point, const Vec3& normal, const Vec3& axis_u);
  // Total force and torque of the particles on the wall in the last step (its attached
  // particles' loads included).
  const WallLoad& wall_load(std::size_t w) const { return wall_loads_.at(w); }
  // Every touching particle and the force it puts on the wall (for a stress profile); an
  // attached particle counts as one point, at its centre's projection on the plane, with the
  // total force it receives.
  std::vector<WallContactPoint> wall_contact_points(std::size_t w) const;

  // --- cell
  const PeriodicCell& cell() const { return cell_; }
  void set_shear_rate(double gamma_dot);  // Lees-Edwards, x along z
  // Rescales the periodic box (and the positions in it) about its lower corner along
  // axis a by `factor` (consolidation of a periodic sample). Small steps keep the
  // neighbour list (the stretch is counted against the skin). The elastic energy the
  // contacts gain is the box's work, counted in the ledger's boundary work.
  void scale_box(int axis, double factor);

  // --- stepping
  void step(std::uint64_t n = 1);
  // The contacts at the present positions, for measurements taken before the first step
  // (their lists are built, and their forces computed, inside step()): builds the lists and
  // evaluates every contact's force with dt = 0, so that nothing moves, no history grows
  // and nothing is dissipated. The next step is the one it would have been without this.
  void evaluate_contacts();
  double timestep() const;  // resolves the automatic timestep when first needed
  // sqrt(m / k) of the stiffest particle, k one contact's translational and rotational
  // stiffness max(kn, 2.5 ks) + ks: the automatic timestep with a safety factor of 1. An
  // estimate, not the exact bound: one linear contact stays stable to about twice it
  // without rolling resistance, 1.6 times with it (kr = ks R^2 adds to the rotation) and
  // 1.2-1.4 times with local damping 0.7 as well; a given timestep may not exceed it.
  double critical_timestep() const;
  void set_timestep(double dt);
  double time() const { return time_; }
  std::uint64_t step_count() const { return steps_; }
  const SimulationSettings& settings() const { return settings_; }
  void set_local_damping(double alpha);
  void set_gravity(const Vec3& g) { settings_.gravity = g; }
  void set_contact_model(const ContactModel& m);
  std::uint64_t neighbor_builds() const { return neighbors_.builds(); }
  // Whether the pair loop prefetched, step by step, and how that was chosen (prefetch_choice.h).
  const PrefetchChoice& prefetch_choice() const { return prefetch_; }
  std::size_t pair_list_size() const { return neighbors_.pairs().size(); }  // Verlet pairs, touching or not
  // Threaded runs: the seconds each thread spent in each phase of the step (empty on one
  // thread; gathered_sums.h).
  const std::vector<GatheredSums::PhaseClock>& thread_phase_clocks() const {
    return neighbors_.gathered_sums().phase_clock;
  }

  // --- measurements
  EnergyReport energy() const;
  double elastic_energy() const;  // J, stored in the touching contacts' springs
  // Calls f(const ContactRecord&) for each touching contact: pairs in list order, then walls
  // (see ContactRecord for attached particles).
  template <class F>
  void for_each_contact(F&& f) const;
  std::vector<ContactRecord> contacts() const;
  std::size_t contact_count() const;  // touching ball-ball + ball-wall

  std::mt19937_64& rng() { return rng_; }

  // Heap bytes held by particles and contact lists (capacity, not size).
  std::size_t memory_bytes() const;

  // Checkpoints (engine/io/checkpoint.h) read and write the whole state.
  friend void save_checkpoint(const Simulation& sim, const std::string& path);
  friend Simulation load_checkpoint(const std::string& path);

 private:
  void prepare();
  void rebuild_if_stale();  // the neighbour lists, when a contact not in them could have formed
  // Positions scaled along `axis` about `lo` by `factor` (scale_box).
  struct Stretch {
    int axis;
    double lo, factor;
  };
  // The touching contacts' elastic energy, and what it would be after `stretch` (the
  // same without one).
  std::array<double, 2> elastic_energies(const Stretch* stretch) const;
  void resolve_timestep() const;
  ContactRecord pair_record(std::size_t k) const;
  ContactRecord wall_record(std::size_t k) const;
  // pair_record(k) as its wall's contact if one side is attached; nothing if both are.
  std::optional<ContactRecord> attached_pair_record(std::size_t k) const;
  void index_attached();

  SimulationSettings settings_;
  PeriodicCell cell_;
  Particles particles_;
  std::vector<Wall> walls_;
  std::vector<WallLoad> wall_loads_;
  std::vector<std::uint32_t> attached_;  // indices of attached particles, ascending
  // Advances one run of particles from inside the pair loop (compute_pair_forces' RangeDone).
  struct AdvanceRange {
    Simulation* sim;
    const MotionSettings* motion;
    static void call(void* context, std::size_t begin, std::size_t end);
  };
  NeighborList neighbors_;
  EnergyLedger ledger_;
  mutable double dt_ = 0.0;
  double skin_ = 0.0;
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  double max_displacement_ = 0.0;  // largest |x - x_ref| since the last build (walls)
  double max_nonaffine_ = 0.0;     // the same less the cell's affine shear (pairs)
  int threads_ = 1;
  std::mt19937_64 rng_;
  std::vector<EnergyIncrement> force_chunks_;
  MotionScratch motion_scratch_;
  PrefetchChoice prefetch_;
  int prefetch_key_ = -1;  // the (size, threads) case prefetch_ was set up for
};

template <class F>
void Simulation::for_each_contact(F&& f) const {
  const PairList& pl = neighbors_.pairs();
  for (std::size_t k = 0; k < pl.size(); ++k) {
    if (!(pl.state[k] & kTouching)) continue;
    if (attached_.empty()) {
      f(pair_record(k));
    } else if (const std::optional<ContactRecord> c = attached_pair_record(k)) {
      f(*c);
    }
  }
  const WallContactList& wl = neighbors_.wall_contacts();
  for (std::size_t k = 0; k < wl.size(); ++k)
    if (wl.state[k] & kTouching) f(wall_record(k));
}

// Love-Weber stress of all contacts in `volume` (Pa, compression positive), row-major
// sigma(a, b) = (1/V) sum force_a branch_b.
Eigen::Matrix3d love_weber_stress(const Simulation& sim, double volume, bool include_walls = true);

}  // namespace shearlab::engine
