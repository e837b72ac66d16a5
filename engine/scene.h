#pragma once
// A generic scene: particles, walls, box, contact model and how long to run; and the
// runner that steps it and records time series and snapshots (engine side of
// `shearlab sim SCENE.json`; the JSON is read in cli/, docs/scene-format.md).
#include <filesystem>
#include <string>
#include <vector>

#include "engine/simulation.h"

namespace shearlab::engine {

struct SceneOutput {
  double interval_s = 0.0;  // time between records; 0 = 100 records over the run
  bool csv = false;         // also series.csv and final_particles.csv
  bool snapshots = true;    // particle states at each record in scene.h5 /frames
};

struct Scene {
  std::string name;
  SimulationSettings settings;
  PeriodicCell cell;
  std::vector<ParticleSpec> particles;
  std::vector<Wall> walls;
  double duration_s = 0.0;
  SceneOutput output;
  std::string spec_text;     // the scene file as given, stored with the results
  std::string source;        // the scene file's path, for errors that only the run can find
  std::string particles_csv;  // the particle file's path ("" = none), for errors
  std::vector<std::filesystem::path> inputs;  // the files read: the run never replaces one
};

struct SceneSummary {
  std::uint64_t steps = 0;
  double time_s = 0.0;
  double timestep_s = 0.0;
  double wall_time_s = 0.0;
  std::size_t records = 0;
  int threads = 1;
  EnergyReport energy;
  std::size_t contacts = 0;
  bool interrupted = false;  // stopped at stop_after_steps with out_dir/checkpoint.h5 written
  bool resumed = false;      // continued from out_dir/checkpoint.h5
};

// Runs the scene and writes out_dir/scene.h5, scene.xmf (with snapshots) and CSV files on
// request; a failed write is a RuntimeError naming the file. Until the run
// ends it writes out_dir/scene.h5.partial, renamed scene.h5 at the end: a run that fails
// leaves the folder's earlier results whole. If out_dir/checkpoint.h5 exists the run
// continues from it (bit for bit as if it had never stopped); the scene must be the one
// that wrote it, its particles included. With stop_after_steps > 0 it stops at the first record at or after that
// step, leaving checkpoint.h5 and scene.h5.partial (a scheduler's time limit, or a restart
// test). Throws InputError for a scene whose fields combine into a run that cannot be done
// (no finite timestep, a given timestep above the critical one or above the duration, more
// than 1e12 steps, records further apart than the duration, spheres overlapping by half their
// radii), for an out_dir holding a test's outputs, and for one holding an input of the scene
// under an output's name, before it writes anything.
SceneSummary run_scene(const Scene& scene, const std::filesystem::path& out_dir, std::uint64_t stop_after_steps = 0);

}  // namespace shearlab::engine
