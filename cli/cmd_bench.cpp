// `shearlab bench`: the shared simple shear workload (docs/performance.md, "DEM engine"):
// a dense periodic packing of 5000 spheres sheared at 10 1/s with the peers' contact
// constants; prints particle-steps per second for each configuration and the stress,
// so that the same packing can be compared with LAMMPS in speed and in result.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <regex>
#include <sstream>

#include "cli/commands.h"
#include "core/errors.h"
#include "engine/io/particle_csv.h"
#include "engine/packing.h"
#include "engine/simulation.h"

namespace shearlab::cli {

namespace {

using namespace engine;

struct BenchOptions {
  std::string packing;          // CSV (id,x,y,z,radius,density) in a periodic cube
  int tile = 1;                 // replicate the packing tile^3 times (larger systems, same state)
  double box_side = 0.0;        // m; 0 = from the packing's "side X m" comment
  std::size_t particles = 5000; // for the generated packing
  std::uint64_t seed = 1;
  std::uint64_t steps = 10000;
  int reps = 1;
  std::string threads = "1,2";
  std::string rolling = "both";  // on | off | both
  double skin = 0.2e-3;          // m; fewer pairs than the peers' 0.3 mm, same results (docs/performance.md)
  bool sort = true;              // spatial sort of the input (locality)
  std::uint64_t shuffle = 0;     // > 0: a random order from this seed instead of the sort
  bool phases = false;           // print where each thread's step time goes (last repetition)
  std::uint64_t series = 0;      // > 0: untimed, print the stress every this many steps
};

// The peers' contact constants (shared bench README).
SimulationSettings workload_settings(bool rolling, int threads, double skin) {
  SimulationSettings s;
  s.contact.stiffness_rule = StiffnessRule::given;
  s.contact.kn = 5e5;
  s.contact.ks = 2.5e5;
  s.contact.normal_viscosity = 1.85e5;  // gamma_n: c_n = gamma_n m*
  s.contact.friction = 0.5;
  s.contact.rolling_resistance = rolling;
  s.contact.no_tension = false;  // as gran/hooke/history without limit_damping
  s.local_damping = 0.0;
  s.timestep = 3.3e-7;
  s.skin = skin;
  s.threads = threads;
  return s;
}

double side_from_comment(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  const std::regex re("side ([0-9.eE+-]+) m");
  while (std::getline(in, line) && !line.empty() && line[0] == '#') {
    std::smatch m;
    if (std::regex_search(line, m, re)) return std::stod(m[1]);
  }
  return 0.0;
}

// Slabs across z, one largest diameter thick, in order; within a slab, the Morton order of
// each particle's cell in x and y. Neighbours in space become neighbours in memory, which
// the force loop's gathers reward, and threads cutting the list take runs of whole slabs:
// the particles two threads share (gathered_sums.h) are then the slabs at the cuts,
// contiguous, and every other block of particles is owned whole and advanced before the
// barrier. In a Morton order of all three axes the shared particles sat in nearly every
// block of the second thread's run (28 of 79 blocks owned whole on the shared workload,
// against 61); two threads ran 14 % faster with the slabs (22 % at 135,000 particles),
// one thread the same (paired alternating runs, docs/performance.md). The slabs lie across
// the shear's gradient, so the flow keeps particles in theirs. Done once, before the run.
void sort_spatially(std::vector<ParticleSpec>& specs, double side) {
  auto spread = [](std::uint64_t v) {  // the bits of v, one in every two
    std::uint64_t x = v & 0xffffffffULL;
    x = (x | x << 16) & 0x0000ffff0000ffffULL;
    x = (x | x << 8) & 0x00ff00ff00ff00ffULL;
    x = (x | x << 4) & 0x0f0f0f0f0f0f0f0fULL;
    x = (x | x << 2) & 0x3333333333333333ULL;
    x = (x | x << 1) & 0x5555555555555555ULL;
    return x;
  };
  double largest = 0.0;
  for (const auto& p : specs) largest = std::max(largest, 2.0 * p.radius);
  const double slabs = std::max(1.0, std::floor(side / std::max(largest, 1e-300)));
  const double cells = 1024.0;
  auto cell = [&](double coordinate, double count) {
    double f = coordinate / side;
    f -= std::floor(f);
    return std::min(static_cast<std::uint64_t>(f * count), static_cast<std::uint64_t>(count) - 1);
  };
  auto key = [&](const ParticleSpec& p) {
    return cell(p.position[2], slabs) << 20 | spread(cell(p.position[0], cells)) | spread(cell(p.position[1], cells)) << 1;
  };
  std::stable_sort(specs.begin(), specs.end(), [&](const ParticleSpec& a, const ParticleSpec& b) { return key(a) < key(b); });
}

// A random order of the particles: the same run with other round-off, since the order of
// each particle's sums follows the order of the list (forces.h). Sheared dense packings
// are chaotic, so such realisations drift apart; their spread is the yardstick for the
// agreement with a peer (bench/engine/agreement.sh). Fisher-Yates on mt19937_64's own
// output, so that the order does not depend on the standard library.
void shuffle_order(std::vector<ParticleSpec>& specs, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (std::size_t i = specs.size(); i > 1; --i) std::swap(specs[i - 1], specs[rng() % i]);
}

std::vector<ParticleSpec> load_or_make(const BenchOptions& o, double& side) {
  if (!o.packing.empty()) {
    auto specs = io::read_particle_csv(o.packing);
    side = o.box_side > 0.0 ? o.box_side : side_from_comment(o.packing);
    if (!(side > 0.0))
      throw InputError(o.packing, "--box", "the packing names no box side ('side X m' comment): give --box");
    return specs;
  }
  // An equivalent packing: d uniform in [1, 2] mm, compressed to solid fraction 0.6 with
  // friction 0.2 (as the peers' prep.lmp), then at rest.
  auto gas = random_periodic_gas(o.particles, 1e-3, 2e-3, 0.3, 2650, o.seed, side);
  SimulationSettings s = workload_settings(false, 1, o.skin);
  s.contact.friction = 0.2;
  s.local_damping = 0.7;
  PeriodicCell cell;
  cell.hi = Vec3::Constant(side);
  cell.periodic = {true, true, true};
  Simulation sim(s, cell);
  for (const auto& p : gas) sim.add_particle(p);
  compress_periodic(sim, 0.6, 5000, 1e-4);
  side = sim.cell().length().x();
  std::vector<ParticleSpec> out;
  for (std::size_t i = 0; i < sim.particle_count(); ++i) {
    ParticleSpec p;
    p.position = sim.particles().position[i] - sim.cell().lo;
    p.radius = sim.particles().radius[i];
    p.density = sim.particles().density[i];
    p.id = sim.particles().id[i];
    out.push_back(p);
  }
  return out;
}

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Result {
  double seconds = 0.0;
  double cpu_seconds = 0.0;  // all threads together; on a shared machine the honest 1-thread figure
  double mean_stress = 0.0, shear_stress = 0.0;  // Pa, compression positive; sigma_xz
  double coordination = 0.0;
  double bytes_per_particle = 0.0;
  std::uint64_t builds = 0;
  double pairs_per_particle = 0.0;
  std::vector<GatheredSums::PhaseClock> phases;  // per thread (threaded runs)
  std::uint64_t steps = 0, steps_prefetched = 0, prefetch_trials = 0;  // engine/prefetch_choice.h
  bool prefetch_tuned = false;
};

// Microseconds per step of each phase of the threaded step, per thread (--phases).
void print_phases(const Result& r) {
  std::printf("  pair loop prefetched in %llu of %llu steps (%s)\n",
              static_cast<unsigned long long>(r.steps_prefetched), static_cast<unsigned long long>(r.steps),
              r.prefetch_tuned
                  ? ("chosen by timing both ways, " + std::to_string(r.prefetch_trials) + " trials").c_str()
                  : "by the list's size");
  const std::vector<GatheredSums::PhaseClock>& phases = r.phases;
  for (std::size_t t = 0; t < phases.size(); ++t) {
    const GatheredSums::PhaseClock& c = phases[t];
    const double per_step = c.steps > 0 ? 1e6 / static_cast<double>(c.steps) : 0.0;
    std::printf(
        "  thread %zu, us per step: pairs %.1f (of which other parts' chunks %.1f, %.2f chunks; waits for earlier "
        "parts %.1f, %.2f waits), own blocks %.1f, barrier wait %.1f, claimed blocks %.1f\n",
        t, c.pairs * per_step, c.stealing * per_step, static_cast<double>(c.chunks_taken) * per_step * 1e-6,
        c.continued_wait * per_step, static_cast<double>(c.continued_waits) * per_step * 1e-6,
        c.own_blocks * per_step, c.wait * per_step, c.claimed_blocks * per_step);
  }
}

Result run_once(const std::vector<ParticleSpec>& specs, double side, bool rolling, int threads, const BenchOptions& o) {
  PeriodicCell cell;
  cell.hi = Vec3::Constant(side);
  cell.periodic = {true, true, true};
  Simulation sim(workload_settings(rolling, threads, o.skin), cell);
  for (ParticleSpec p : specs) {
    p.rolling_friction = 0.1;
    // The affine start of simple shear: v_x = gamma_dot (z - L/2).
    p.velocity = Vec3(10.0 * (p.position.z() - 0.5 * side), 0, 0);
    p.angular_velocity = Vec3::Zero();
    sim.add_particle(p);
  }
  sim.set_shear_rate(10.0);
  if (o.series > 0) {
    // The agreement check (untimed): the same rows as the peers' thermo output.
    std::printf("%8s %14s %14s %14s %14s %14s %8s\n", "step", "p_Pa", "sxx_Pa", "syy_Pa", "szz_Pa", "sxz_Pa", "Z");
    for (std::uint64_t s = 0; s <= o.steps; s += o.series) {
      if (s > 0) sim.step(o.series);
      const Eigen::Matrix3d sig = love_weber_stress(sim, sim.cell().volume());
      std::printf("%8llu %14.6f %14.6f %14.6f %14.6f %14.6f %8.4f\n", static_cast<unsigned long long>(s),
                  sig.trace() / 3.0, sig(0, 0), sig(1, 1), sig(2, 2), 0.5 * (sig(0, 2) + sig(2, 0)),
                  2.0 * static_cast<double>(sim.contact_count()) / static_cast<double>(sim.particle_count()));
    }
    return {};
  }
  sim.step(1);  // builds the list and touches the memory: not part of the figure
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = process_cpu_seconds();
  sim.step(o.steps - 1);
  Result r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu_seconds = process_cpu_seconds() - c0;
  r.seconds *= static_cast<double>(o.steps) / static_cast<double>(o.steps - 1);
  r.cpu_seconds *= static_cast<double>(o.steps) / static_cast<double>(o.steps - 1);
  const Eigen::Matrix3d sig = love_weber_stress(sim, sim.cell().volume());
  r.mean_stress = sig.trace() / 3.0;
  r.shear_stress = 0.5 * (sig(0, 2) + sig(2, 0));
  r.coordination = 2.0 * static_cast<double>(sim.contact_count()) / static_cast<double>(sim.particle_count());
  r.bytes_per_particle = static_cast<double>(sim.memory_bytes()) / static_cast<double>(sim.particle_count());
  r.builds = sim.neighbor_builds();
  r.pairs_per_particle = static_cast<double>(sim.pair_list_size()) / static_cast<double>(sim.particle_count());
  r.phases = sim.thread_phase_clocks();
  r.steps = sim.prefetch_choice().steps();
  r.steps_prefetched = sim.prefetch_choice().steps_prefetched();
  r.prefetch_trials = sim.prefetch_choice().trials();
  r.prefetch_tuned = sim.prefetch_choice().tuned();
  return r;
}

std::vector<int> parse_threads(const std::string& s) {
  std::vector<int> out;
  std::stringstream in(s);
  std::string tok;
  while (std::getline(in, tok, ',')) {
    try {
      const int t = std::stoi(tok);
      if (t < 1) throw std::invalid_argument("");
      out.push_back(t);
    } catch (const std::exception&) {
      throw InputError("command line", "--threads", "must be a list of positive integers, got '" + s + "'");
    }
  }
  return out;
}

void run_bench(const BenchOptions& o) {
  if (o.steps < 2) throw InputError("command line", "--steps", "must be >= 2");
  if (o.rolling != "on" && o.rolling != "off" && o.rolling != "both")
    throw InputError("command line", "--rolling", "must be on, off or both");
  const std::vector<int> threads = parse_threads(o.threads);
  double side = 0.0;
  std::vector<ParticleSpec> specs = load_or_make(o, side);
  if (o.tile < 1 || o.tile > 20) throw InputError("command line", "--tile", "must be in [1, 20]");
  if (o.tile > 1) {
    specs = periodic_tiling(specs, Vec3::Zero(), Vec3::Constant(side), o.tile);
    side *= o.tile;
  }
  if (o.shuffle > 0)
    shuffle_order(specs, o.shuffle);
  else if (o.sort)
    sort_spatially(specs, side);
  std::printf("shearlab bench: %zu spheres, periodic cube %.6g m, simple shear 10 1/s, dt 3.3e-7 s, %llu steps%s\n",
              specs.size(), side, static_cast<unsigned long long>(o.steps),
              o.packing.empty() ? " (generated packing)" : "");
  if (o.series == 0)
    std::printf("%-8s %-7s %9s %9s %16s %16s %11s %11s %6s %6s %7s %6s\n", "rolling", "threads", "loop_s", "cpu_s",
              "particle-steps/s", "per-cpu-second", "p_Pa", "tau_xz_Pa", "Z", "pairs", "B/part", "builds");
  std::vector<std::pair<bool, const char*>> modes;
  if (o.rolling != "off") modes.push_back({true, "on"});
  if (o.rolling != "on") modes.push_back({false, "off"});
  for (const auto& [rolling, name] : modes) {
    for (int t : threads) {
      std::vector<double> secs, cpus;
      Result last;
      if (o.series > 0) {
        std::printf("rolling %s:\n", name);
        run_once(specs, side, rolling, t, o);
        continue;
      }
      for (int k = 0; k < o.reps; ++k) {
        last = run_once(specs, side, rolling, t, o);
        secs.push_back(last.seconds);
        cpus.push_back(last.cpu_seconds);
      }
      std::sort(secs.begin(), secs.end());
      std::sort(cpus.begin(), cpus.end());
      const double median = secs[secs.size() / 2];
      const double cpu = cpus[cpus.size() / 2];
      const double work = static_cast<double>(specs.size()) * static_cast<double>(o.steps);
      std::printf("%-8s %-7d %9.3f %9.3f %16.3e %16.3e %11.6g %11.6g %6.3f %6.2f %7.0f %6llu\n", name, t, median, cpu,
                  work / median, work / cpu, last.mean_stress,
                  last.shear_stress, last.coordination, last.pairs_per_particle, last.bytes_per_particle,
                  static_cast<unsigned long long>(last.builds));
      if (o.phases) print_phases(last);
      std::fflush(stdout);
    }
  }
}

}  // namespace

void register_bench(CLI::App& app, Context&) {
  auto o = std::make_shared<BenchOptions>();
  auto* cmd = app.add_subcommand("bench", "Run the engine benchmark workload (simple shear of a periodic packing)");
  cmd->add_option("--packing", o->packing, "CSV packing id,x,y,z,radius,density (default: generate one)");
  cmd->add_option("--box", o->box_side, "side of the periodic cube, m (default: from the packing's comment)");
  cmd->add_option("--tile", o->tile, "replicate the packing N x N x N (scaling runs)")->capture_default_str();
  cmd->add_option("--particles", o->particles, "spheres in the generated packing")->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the generated packing")->capture_default_str();
  cmd->add_option("--steps", o->steps, "timed steps")->capture_default_str();
  cmd->add_option("--reps", o->reps, "repetitions per configuration (the median is shown)")->capture_default_str();
  cmd->add_option("--threads", o->threads, "comma-separated thread counts")->capture_default_str();
  cmd->add_option("--rolling", o->rolling, "rolling resistance: on | off | both")->capture_default_str();
  cmd->add_option("--skin", o->skin, "Verlet skin, m")->capture_default_str();
  cmd->add_flag("!--no-sort", o->sort, "keep the input order (no spatial sort)");
  cmd->add_option("--shuffle", o->shuffle,
                  "a random particle order from this seed (> 0) instead of the sort: the same run with other "
                  "round-off (agreement checks; slower)");
  cmd->add_flag("--phases", o->phases,
                "threaded runs: print each thread's time per step in each phase (last repetition)");
  cmd->add_option("--series", o->series, "untimed: print the stress every N steps (agreement with a peer)");
  cmd->callback([o] { run_bench(*o); });
}

}  // namespace shearlab::cli
