// The stage loop of a test run, its checkpoints, progress and blow-up checks.
#include "engine/protocols/test_run.h"

#include <cstring>
#include <filesystem>
#include "core/errors.h"
#include "engine/io/test_output.h"
#include "engine/io/test_xdmf.h"
#include "engine/protocols/blow_up.h"
#include "engine/protocols/test_checkpoint.h"

namespace shearlab::engine::detail {

TestSummary TestRun::run() {
  const auto checkpoint = o_.out_dir / "checkpoint.h5";
  if (std::filesystem::exists(checkpoint)) {
    RunCheckpoint c = read_run_checkpoint(checkpoint);
    if (c.spec_hash != t_.spec_hash)
      throw InputError(checkpoint.string(), "spec_hash",
                       "the checkpoint belongs to another spec; remove it to start afresh");
    if (c.state.size() != sizeof s_)
      throw RuntimeError(checkpoint.string() +
                         ": written by another build of the apparatus; remove it to start afresh");
    sim_ = std::move(c.sim);
    std::memcpy(&s_, c.state.data(), sizeof s_);
    rows_ = std::move(c.rows);
    snapshots_ = std::move(c.snapshots);
    tracker_.restore(c.tracker);
    if (s_.e0_generation != t_.specimen.e0) d_ = derive(t_, s_.e0_generation);  // a later pass
    restore_box();
    wall_time_before_ = s_.wall_time_s;
  } else {
    build();
  }
  while (s_.stage != Stage::done) {
    switch (s_.stage) {
      case Stage::growth:
        grow();
        break;
      case Stage::pressure_growth:
        grow_under_pressure();
        break;
      case Stage::settle:
        settle();
        break;
      case Stage::consolidation:
        consolidate();
        break;
      case Stage::shear:
        shear();
        break;
      case Stage::done:
        break;
    }
    maybe_checkpoint();
    if (o_.stop && o_.stop->load(std::memory_order_relaxed) && s_.stage != Stage::done) {
      write_checkpoint();
      throw Interrupted(o_.out_dir.string() + ": stopped on request; checkpoint.h5 written, the same command resumes");
    }
  }
  finish_outputs();
  std::error_code ec;
  std::filesystem::remove(checkpoint, ec);
  return summary();
}

void TestRun::check_stability() const {
  StabilityProbe probe;
  const Particles& p = sim_->particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.position[i].allFinite() || !p.velocity[i].allFinite()) probe.all_finite = false;
    if (is_periodic(t_.protocol) || sim_->attached(i)) continue;  // glued grains sit on their plate
    const Vec3& x = p.position[i];
    for (std::size_t w : {box_.bottom, box_.top, box_.left, box_.right}) {
      const Wall& wall = sim_->wall(w);
      probe.worst_escape = std::max(probe.worst_escape, -(x - wall.point).dot(wall.normal));
    }
  }
  const EnergyReport e = sim_->energy();
  probe.kinetic_J = e.kinetic;
  probe.elastic_J = e.elastic;
  probe.boundary_work_J = e.ledger.boundary_work;
  BlowUpLimits limits;
  limits.escape_distance = d_.d_max;
  if (const auto reason = blow_up_reason(probe, limits))
    throw RuntimeError("the simulation blew up at step " + std::to_string(sim_->step_count()) +
                       ": " + *reason);
}

void TestRun::enter(Stage s) {
  s_.stage = s;
  s_.stage_steps = 0;
}

void TestRun::report(const char* phase, double fraction) {
  ProgressState p;
  p.phase = phase;
  p.gamma = s_.stage == Stage::shear ? gamma() : 0.0;
  p.cycle = s_.stage == Stage::shear ? cycles() : 0.0;
  p.fraction = fraction;
  char detail[96];
  std::snprintf(detail, sizeof detail, "sigma_z %.1f kPa  step %llu", vertical_stress() * kPa,
                static_cast<unsigned long long>(sim_->step_count()));
  p.detail = detail;
  progress_.update(p);
}

double TestRun::wall_time() const {
  return wall_time_before_ +
         std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

void TestRun::maybe_checkpoint() {
  if (s_.stage == Stage::done) return;
  if (std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint_).count() <
      t_.numerics.checkpoint_interval_s)
    return;
  write_checkpoint();
}

void TestRun::write_checkpoint() {
  last_checkpoint_ = std::chrono::steady_clock::now();
  s_.wall_time_s = wall_time();
  RunCheckpointView view{t_.spec_hash,
                         *sim_,
                         std::span<const char>(reinterpret_cast<const char*>(&s_), sizeof s_),
                         rows_,
                         snapshots_,
                         tracker_.state()};
  write_run_checkpoint(o_.out_dir / "checkpoint.h5", view);
  if (o_.after_checkpoint) o_.after_checkpoint(s_.earlier_pass_steps + sim_->step_count());
}

void TestRun::finish_outputs() {
  TestIdentity id{t_.test_id, protocol_name(t_.protocol), t_.engine_version, t_.build,
                  t_.spec_json};
  write_test_file(o_.out_dir / "test.h5", id, rows_, snapshots_);
  write_xdmf(o_.out_dir / "test.xmf", "test.h5", snapshots_);
  ProgressState p;
  p.phase = "done";
  p.gamma = gamma();
  p.cycle = cycles();
  p.fraction = 1.0;
  progress_.finish(p);
}
}  // namespace shearlab::engine::detail
