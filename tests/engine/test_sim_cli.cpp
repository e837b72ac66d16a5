// `shearlab sim SCENE.json`: runs a scene, writes its files; bad input names the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/io/hdf5_file.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

using shearlab::test::run_shearlab;
using shearlab::test::TempDir;

namespace {

const char* kScene = R"({
  "name": "two spheres on a floor",
  "contact": {"stiffness": "given", "kn_N_m": 1e5, "ks_N_m": 5e4, "friction": 0.5, "normal_damping_ratio": 0.3},
  "numerics": {"local_damping": 0.0},
  "gravity_m_s2": [0, 0, -9.81],
  "particle_defaults": {"radius_m": 0.001, "rolling_friction": 0.1},
  "particles_csv": "spheres.csv",
  "walls": [{"name": "floor", "point_m": [0, 0, 0], "normal": [0, 0, 1], "friction": 0.3}],
  "duration_s": 0.05,
  "output": {"interval_s": 0.005, "csv": true}
})";

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace

TEST(SimCommand, runs_a_scene_and_writes_series_snapshots_and_summary) {
  TempDir dir;
  write(dir / "scene.json", kScene);
  write(dir / "spheres.csv", "# two spheres\nid,x,y,z,radius,density\n1,0,0,0.00101,0.001,2650\n2,0.003,0,0.00102,0.001,2650\n");
  const auto r = run_shearlab("sim '" + (dir / "scene.json").string() + "' --out '" + (dir / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "summary.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "series.csv"));
  shearlab::engine::io::Hdf5File h5((dir / "out" / "scene.h5").string(), shearlab::engine::io::Hdf5File::Mode::read);
  std::vector<double> t, fz;
  h5.read("/series/time_s", t);
  EXPECT_EQ(t.size(), 11u);  // the start and every 5 ms of 50 ms
  h5.read("/series/walls/0/force_N", fz);
  // At the end both spheres rest on the floor: it carries their weight (2 %).
  const double weight = 2 * 2650 * 4.0 / 3.0 * 3.14159265358979 * 1e-9 * 9.81;
  EXPECT_NEAR(-fz.back(), weight, 0.02 * weight);
  EXPECT_TRUE(h5.exists("/frames/0010/position"));
  EXPECT_EQ(h5.attribute_string("/series/walls/0", "name"), "floor");
}

TEST(SimCommand, bad_field_is_rejected_with_its_json_path) {
  TempDir dir;
  std::string bad = kScene;
  bad.replace(bad.find("\"friction\": 0.3"), 15, "\"friction\": -1");
  write(dir / "scene.json", bad);
  write(dir / "spheres.csv", "x,y,z,radius\n0,0,0.0015,0.001\n");
  const auto r = run_shearlab("sim '" + (dir / "scene.json").string() + "' --out '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("walls[0].friction"), std::string::npos) << r.output;
}

TEST(SimCommand, unknown_field_is_rejected) {
  TempDir dir;
  std::string bad = kScene;
  bad.replace(bad.find("\"duration_s\""), 12, "\"duration\"");
  write(dir / "scene.json", bad);
  write(dir / "spheres.csv", "x,y,z,radius\n0,0,0.0015,0.001\n");
  const auto r = run_shearlab("sim '" + (dir / "scene.json").string() + "' --out '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("duration"), std::string::npos) << r.output;
}

TEST(SimCommand, test_spec_with_protocol_goes_to_the_apparatus) {
  // A test spec is checked by the apparatus' resolver: this one lacks required fields.
  TempDir dir;
  write(dir / "spec.json", R"({"spec_version": 1, "test_id": "T1", "protocol": "drained_monotonic"})");
  const auto r = run_shearlab("sim '" + (dir / "spec.json").string() + "' --out '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("specimen.e0"), std::string::npos) << r.output;
}

TEST(SimCommand, worked_example_of_the_scene_format_settles_both_spheres_on_the_floor) {
  // tests/engine/data/two_spheres_on_a_floor.json is the example of docs/scene-format.md.
  TempDir dir;
  const std::string scene = std::string(SHEARLAB_SOURCE_DIR) + "/tests/engine/data/two_spheres_on_a_floor.json";
  const auto r = run_shearlab("sim '" + scene + "' --out '" + (dir / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  shearlab::engine::io::Hdf5File h5((dir / "out" / "scene.h5").string(), shearlab::engine::io::Hdf5File::Mode::read);
  std::vector<double> f, ke;
  h5.read("/series/walls/0/force_N", f);
  h5.read("/series/kinetic_J", ke);
  const double weight = 2 * 2650 * 4.0 / 3.0 * 3.14159265358979 * 1e-9 * 9.81;
  EXPECT_NEAR(-f.back(), weight, 1e-3 * weight);  // 0.1 %: at rest, the floor carries both
  EXPECT_LT(ke.back(), 1e-12);
}

namespace {
std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
}  // namespace

TEST(SimCommand, run_split_at_a_checkpoint_and_resumed_in_a_new_process_equals_the_whole_run) {
  TempDir dir;
  const std::string scene = std::string(SHEARLAB_SOURCE_DIR) + "/tests/engine/data/two_spheres_on_a_floor.json";
  const auto whole = run_shearlab("sim '" + scene + "' --out '" + (dir / "whole").string() + "'");
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  const auto first = run_shearlab("sim '" + scene + "' --out '" + (dir / "split").string() + "' --stop-after-steps 50000");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  ASSERT_TRUE(std::filesystem::exists(dir / "split" / "checkpoint.h5"));
  const auto second = run_shearlab("sim '" + scene + "' --out '" + (dir / "split").string() + "'");
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "split" / "checkpoint.h5"));
  // Every digit (%.17g) of every particle, and the whole series, are the same.
  EXPECT_EQ(slurp(dir / "whole" / "final_particles.csv"), slurp(dir / "split" / "final_particles.csv"));
  EXPECT_EQ(slurp(dir / "whole" / "series.csv"), slurp(dir / "split" / "series.csv"));
}

// A checkpoint that cannot be read (here its masses cut short) stops the resumed run
// with exit code 2 and a message naming the file and the dataset; the file stays, for
// whoever looks into it, and no output of the first part is overwritten.
TEST(SimCommand, a_damaged_checkpoint_is_refused_with_exit_code_2_and_kept) {
  TempDir dir;
  const std::string scene = std::string(SHEARLAB_SOURCE_DIR) + "/tests/engine/data/two_spheres_on_a_floor.json";
  const auto first = run_shearlab("sim '" + scene + "' --out '" + (dir / "split").string() + "' --stop-after-steps 50000");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const auto checkpoint = dir / "split" / "checkpoint.h5";
  ASSERT_TRUE(std::filesystem::exists(checkpoint));
  {
    shearlab::engine::io::Hdf5File f(checkpoint.string(), shearlab::engine::io::Hdf5File::Mode::append);
    std::vector<double> mass;
    f.read("/particles/mass", mass);
    ASSERT_GE(mass.size(), 2u);
    mass.pop_back();
    f.write("/particles/mass", mass);
  }
  const std::string outputs_before = slurp(dir / "split" / "scene.h5");
  ASSERT_FALSE(outputs_before.empty());
  const auto second = run_shearlab("sim '" + scene + "' --out '" + (dir / "split").string() + "'");
  EXPECT_EQ(second.exit_code, 2) << second.output;
  EXPECT_NE(second.output.find("checkpoint.h5"), std::string::npos) << second.output;
  EXPECT_NE(second.output.find("/particles/mass"), std::string::npos) << second.output;
  EXPECT_TRUE(std::filesystem::exists(checkpoint));
  EXPECT_EQ(slurp(dir / "split" / "scene.h5"), outputs_before);
}
