#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "engine/io/test_output.h"
#include "engine/protocols/simple_shear_test.h"
#include "tests/engine/apparatus/small_specimen.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

using namespace shearlab;
using namespace shearlab::engine;

namespace {

struct Stop {};  // thrown from the checkpoint hook: the run dies there, as if killed

std::vector<SeriesRow> series_of(const std::filesystem::path& dir) {
  const io::Hdf5File f((dir / "test.h5").string(), io::Hdf5File::Mode::read);
  return read_series(f, "/series");
}

void expect_identical(const std::vector<SeriesRow>& a, const std::vector<SeriesRow>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t c = 0; c < series_columns.size(); ++c)
      ASSERT_EQ(a[i].*series_columns[c], b[i].*series_columns[c]) << series_column_names[c] << " row " << i;
    ASSERT_EQ(a[i].stress_tensor_kPa, b[i].stress_tensor_kPa) << "row " << i;
  }
}

// Runs t whole into one folder, and into another stopped at the first checkpoint past a
// fraction of the steps (90 %: after generation and consolidation) and then resumed.
struct StopAndResume {
  TestSummary whole, again;
  std::uint64_t stopped_at = 0;
  bool checkpoint_left = false;  // checkpoint.h5 present after the stop
};
StopAndResume stop_and_resume(const TestDefinition& t, const test::TempDir& reference,
                              const test::TempDir& resumed, double stop_fraction = 0.9) {
  StopAndResume out;
  RunOptions o;
  o.threads = 1;
  o.out_dir = reference.path();
  out.whole = run_simple_shear_test(t, o);
  o.out_dir = resumed.path();
  int checkpoints = 0;
  o.after_checkpoint = [&](std::uint64_t step) {
    if (++checkpoints == 1 || step < stop_fraction * static_cast<double>(out.whole.steps)) return;
    out.stopped_at = step;
    throw Stop{};
  };
  EXPECT_THROW(run_simple_shear_test(t, o), Stop);
  out.checkpoint_left = std::filesystem::exists(resumed / "checkpoint.h5");
  o.after_checkpoint = nullptr;
  if (out.stopped_at > 0) out.again = run_simple_shear_test(t, o);
  return out;
}

}  // namespace

TEST(Resume, a_run_stopped_after_a_checkpoint_resumes_to_the_identical_end) {
  auto t = test::small_specimen(Protocol::undrained_monotonic, 0.70);
  t.shear.gamma_max = 0.03;
  t.numerics.checkpoint_interval_s = 0.0;  // a checkpoint after every chunk of steps
  test::TempDir reference, resumed;
  const StopAndResume r = stop_and_resume(t, reference, resumed);
  ASSERT_GT(r.stopped_at, 0u);
  ASSERT_TRUE(r.checkpoint_left);
  EXPECT_EQ(r.again.steps, r.whole.steps);
  expect_identical(series_of(reference.path()), series_of(resumed.path()));
  EXPECT_FALSE(std::filesystem::exists(resumed / "checkpoint.h5"));
}

TEST(Resume, a_run_with_glued_grain_plates_resumes_to_the_identical_end) {
  // The checkpoint keeps which particles are attached to which plate.
  auto t = test::small_specimen(Protocol::drained_monotonic, 0.75);
  t.material.plate_roughness = PlateRoughness::glued_grains;
  t.shear.gamma_max = 0.03;
  t.numerics.checkpoint_interval_s = 0.0;
  test::TempDir reference, resumed;
  const StopAndResume r = stop_and_resume(t, reference, resumed);
  ASSERT_GT(r.stopped_at, 0u);
  EXPECT_EQ(r.again.steps, r.whole.steps);
  EXPECT_EQ(r.again.n_particles, r.whole.n_particles);
  expect_identical(series_of(reference.path()), series_of(resumed.path()));
}


TEST(Resume, a_run_stopped_in_its_second_generation_pass_resumes_to_the_identical_end) {
  // A loose target is generated twice (e0 is reached after consolidation); the stop falls
  // in the second pass, whose radii the resumed run must sample again from its target.
  auto t = test::small_specimen(Protocol::undrained_monotonic, 0.95);
  t.shear.gamma_max = 0.005;
  t.numerics.checkpoint_interval_s = 0.0;
  test::TempDir reference, resumed;
  const StopAndResume r = stop_and_resume(t, reference, resumed, 0.6);
  ASSERT_GE(r.whole.generation_passes, 2);
  ASSERT_GT(r.stopped_at, 0u);
  ASSERT_TRUE(r.checkpoint_left);
  EXPECT_EQ(r.again.steps, r.whole.steps);
  EXPECT_EQ(r.again.e0, r.whole.e0);
  EXPECT_EQ(r.again.generation_passes, r.whole.generation_passes);
  EXPECT_EQ(r.again.n_particles, r.whole.n_particles);
  expect_identical(series_of(reference.path()), series_of(resumed.path()));
}

namespace {
// A small cyclic test with checkpoints every `checkpoint_interval_s`, run whole into
// DIR/ref, then in a new process that `kill_command` (e.g. "kill -9") stops once the file
// `ready` exists in its folder and `delay_s` more have passed; that folder must then hold a
// checkpoint and no summary, and the same command there must end as the whole run did, bit
// for bit. Returns the stopped process's exit status (128 + the signal for one it ended).
int stop_in_a_new_process_and_resume(double checkpoint_interval_s, const std::string& kill_command,
                                     const std::string& ready, double delay_s) {
  const std::string spec = R"({
    "test_id": "stop", "protocol": "undrained_cyclic",
    "specimen": {"length_mm": 14, "height_mm": 10, "e0": 0.86},
    "consolidation": {"sigma_z0_kPa": 200},
    "shear": {"csr": 0.12, "n_cycles_max": 3, "inertial_number_max": 1e-2},
    "numerics": {"checkpoint_interval_s": )" + std::to_string(checkpoint_interval_s) + "}}";
  test::TempDir dir;
  std::ofstream(dir / "spec.json") << spec;
  const std::string spec_path = (dir / "spec.json").string();
  const auto ref = dir / "ref", stopped = dir / "stopped";
  EXPECT_EQ(test::run_shearlab("sim '" + spec_path + "' --quiet --out '" + ref.string() + "'").exit_code, 0);
  const std::string ready_path = (stopped / ready).string();
  const std::string script = "'" + std::string(SHEARLAB_BIN) + "' sim '" + spec_path + "' --quiet --out '" +
                             stopped.string() + "' & pid=$!; n=0; until [ -f '" + ready_path +
                             "' ] || [ $n -gt 2000 ]; do sleep 0.01; n=$((n+1)); done; sleep " +
                             std::to_string(delay_s) + "; " + kill_command + " $pid; wait $pid; echo rc=$?";
  std::ofstream(dir / "stop.sh") << script << "\n";
  const auto k = test::run_command("bash '" + (dir / "stop.sh").string() + "'");
  const auto at = k.output.rfind("rc=");
  if (at == std::string::npos) {
    ADD_FAILURE() << k.output;
    return -1;
  }
  EXPECT_FALSE(std::filesystem::exists(stopped / "summary.json")) << "the run finished before it was stopped";
  EXPECT_TRUE(std::filesystem::exists(stopped / "checkpoint.h5"));
  const auto r = test::run_shearlab("sim '" + spec_path + "' --quiet --out '" + stopped.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (r.exit_code == 0) {
    expect_identical(series_of(ref), series_of(stopped));
    std::ifstream a(ref / "summary.json"), b(stopped / "summary.json");
    const auto sa = nlohmann::json::parse(a), sb = nlohmann::json::parse(b);
    EXPECT_EQ(sa["steps"], sb["steps"]);
    EXPECT_EQ(sa["n_liq"], sb["n_liq"]);
    EXPECT_EQ(sa["final"], sb["final"]);
  }
  return std::stoi(k.output.substr(at + 3));
}
}  // namespace

TEST(Resume, a_sigkilled_cyclic_test_resumes_to_the_identical_end) {
  // SIGKILL as soon as the first checkpoint is there (early: in generation or
  // consolidation; the in-process test above stops during shear). Checkpoints come every
  // 0.3 s and the run takes several seconds, so it dies mid-run whatever the machine's load.
  EXPECT_EQ(stop_in_a_new_process_and_resume(0.3, "kill -9", "checkpoint.h5", 0), 128 + 9);
}

TEST(Resume, a_sigtermed_test_writes_its_checkpoint_exits_143_and_resumes_to_the_identical_end) {
  // SIGTERM (a worker stopping its jobs, scancel) used to end the run at once, losing the
  // work since the last checkpoint (every 60 s by default): here the interval is longer
  // than the run, so only the stop itself can leave a checkpoint.
  EXPECT_EQ(stop_in_a_new_process_and_resume(3600, "kill -TERM", "progress.json", 0.3), 128 + 15);
}
