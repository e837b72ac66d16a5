// `shearlab sim SCENE.json`: runs a scene, writes its files; bad input names the field.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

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
  // A stopped run's results so far are in scene.h5.partial (scene.h5 once it ends).
  EXPECT_FALSE(std::filesystem::exists(dir / "split" / "scene.h5"));
  const std::string outputs_before = slurp(dir / "split" / "scene.h5.partial");
  ASSERT_FALSE(outputs_before.empty());
  const auto second = run_shearlab("sim '" + scene + "' --out '" + (dir / "split").string() + "'");
  EXPECT_EQ(second.exit_code, 2) << second.output;
  EXPECT_NE(second.output.find("checkpoint.h5"), std::string::npos) << second.output;
  EXPECT_NE(second.output.find("/particles/mass"), std::string::npos) << second.output;
  EXPECT_TRUE(std::filesystem::exists(checkpoint));
  EXPECT_EQ(slurp(dir / "split" / "scene.h5.partial"), outputs_before);
}

namespace {

// Every file in a folder, by name, with its bytes.
std::map<std::string, std::string> folder(const std::filesystem::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) out[e.path().filename().string()] = slurp(e.path());
  return out;
}

std::string sim(const std::filesystem::path& scene, const std::filesystem::path& out, const std::string& more = "") {
  return "sim '" + scene.string() + "' --out '" + out.string() + "'" + more;
}

}  // namespace

// Bad input that only the run can find (the box against the particles, the timestep
// against their stiffness, two spheres at one point) is refused with exit code 2 before
// anything is written: the folder's earlier results stay as they were, byte for byte.
TEST(SimCommand, a_scene_the_run_finds_impossible_is_refused_and_leaves_earlier_results_whole) {
  TempDir dir;
  const std::filesystem::path good = std::string(SHEARLAB_SOURCE_DIR) + "/tests/engine/data/two_spheres_on_a_floor.json";
  ASSERT_EQ(run_shearlab(sim(good, dir / "out")).exit_code, 0);
  const auto before = folder(dir / "out");
  ASSERT_TRUE(before.count("scene.h5") && before.count("summary.json"));
  const std::string sphere = R"({"position_m": [0.005, 0.005, 0.005], "radius_m": 0.001})";
  const struct {
    const char* what;
    std::string scene;
    const char* field;
  } cases[] = {
      {"box smaller than a diameter",
       R"({"box": {"lo_m": [0,0,0], "hi_m": [0.001,0.01,0.01], "periodic": [true,true,true]},
           "particles": [{"position_m": [0.0005, 0.005, 0.005], "radius_m": 0.001}], "duration_s": 0.001})",
       "box"},
      {"timestep above the critical one",
       R"({"numerics": {"timestep_s": 0.001}, "particles": [)" + sphere + R"(], "duration_s": 0.01})",
       "numerics.timestep_s"},
      {"two spheres at one point",
       R"({"particles": [)" + sphere + ", " + sphere + R"(], "duration_s": 0.001})", "particles"},
  };
  for (const auto& c : cases) {
    write(dir / "bad.json", c.scene);
    const auto r = run_shearlab(sim(dir / "bad.json", dir / "out"));
    EXPECT_EQ(r.exit_code, 2) << c.what << ": " << r.output;
    EXPECT_NE(r.output.find("bad.json: " + std::string(c.field) + ":"), std::string::npos) << c.what << ": " << r.output;
    EXPECT_EQ(folder(dir / "out"), before) << c.what;
  }
}

// A checkpoint continues the run that wrote it: the scene given to continue it must be
// that one, or the results would mix two scenes under one name.
TEST(SimCommand, a_checkpoint_of_another_scene_is_refused) {
  TempDir dir;
  const std::filesystem::path scene = std::string(SHEARLAB_SOURCE_DIR) + "/tests/engine/data/two_spheres_on_a_floor.json";
  ASSERT_EQ(run_shearlab(sim(scene, dir / "out", " --stop-after-steps 50000")).exit_code, 0);
  ASSERT_TRUE(std::filesystem::exists(dir / "out" / "checkpoint.h5"));
  const auto before = folder(dir / "out");
  std::string other = slurp(scene);  // the same scene with its friction edited
  const auto at = other.find("\"friction\": 0.5");
  ASSERT_NE(at, std::string::npos);
  other.replace(at, 15, "\"friction\": 0.6");
  write(dir / "other.json", other);
  const auto r = run_shearlab(sim(dir / "other.json", dir / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("checkpoint.h5: was written by a run of another scene"), std::string::npos) << r.output;
  EXPECT_EQ(folder(dir / "out"), before);
  // The scene that wrote it continues, and ends with scene.h5 in place of the partial file.
  ASSERT_EQ(run_shearlab(sim(scene, dir / "out")).exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "scene.h5"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "scene.h5.partial"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "checkpoint.h5"));
}

// A scene's spec is stored in scene.h5 whole, however many particles it lists inline (an
// attribute of the oldest HDF5 format holds 64 KiB, about 300 particles); and the first
// record shows the contacts the particles start with.
TEST(SimCommand, a_scene_of_many_inline_particles_is_stored_whole_and_its_first_record_has_its_contacts) {
  TempDir dir;
  std::string particles;
  for (int i = 0; i < 1500; ++i) {
    // Pairs 1.9 mm apart in x (0.1 mm overlap), the pairs 5 mm apart.
    const double x = 0.005 * (i / 2 % 30) + 0.0019 * (i % 2), y = 0.005 * (i / 60), z = 0.001;
    particles += std::string(i ? ", " : "") + "{\"position_m\": [" + std::to_string(x) + ", " + std::to_string(y) +
                 ", " + std::to_string(z) + "], \"radius_m\": 0.001}";
  }
  write(dir / "many.json", R"({"particles": [)" + particles + R"(], "duration_s": 1e-4})");
  const auto r = run_shearlab(sim(dir / "many.json", dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  shearlab::engine::io::Hdf5File h5((dir / "out" / "scene.h5").string(), shearlab::engine::io::Hdf5File::Mode::read);
  EXPECT_GT(h5.attribute_string("/", "spec").size(), 65536u);
  EXPECT_NE(h5.attribute_string("/", "spec").find("\"position_m\""), std::string::npos);
  std::vector<double> contacts, elastic;
  h5.read("/series/contacts", contacts);
  h5.read("/series/elastic_J", elastic);
  ASSERT_FALSE(contacts.empty());
  EXPECT_EQ(contacts[0], 750.0);
  EXPECT_GT(elastic[0], 0.0);
}

// Particles read from a CSV file are not in the scene's JSON text: a checkpoint must also
// refuse to continue once the file has been edited, or the run would finish with the old
// particles under the new file's name.
TEST(SimCommand, a_checkpoint_is_refused_once_its_particle_file_was_edited) {
  TempDir dir;
  write(dir / "scene.json", kScene);
  write(dir / "spheres.csv", "x,y,z,radius\n0,0,0.00101,0.001\n0.003,0,0.00102,0.001\n");
  ASSERT_EQ(run_shearlab(sim(dir / "scene.json", dir / "out", " --stop-after-steps 5000")).exit_code, 0);
  ASSERT_TRUE(std::filesystem::exists(dir / "out" / "checkpoint.h5"));
  write(dir / "spheres.csv", "x,y,z,radius\n0,0,0.00101,0.001\n0.003,0,0.00102,0.0011\n");
  const auto before = folder(dir / "out");
  const auto r = run_shearlab(sim(dir / "scene.json", dir / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("checkpoint.h5: the particles changed since the checkpoint was written"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("spheres.csv"), std::string::npos) << r.output;
  EXPECT_EQ(folder(dir / "out"), before);
  // With the file as it was, the run continues.
  write(dir / "spheres.csv", "x,y,z,radius\n0,0,0.00101,0.001\n0.003,0,0.00102,0.001\n");
  EXPECT_EQ(run_shearlab(sim(dir / "scene.json", dir / "out")).exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "scene.h5"));
}

// A run's end state fed back as the next run's particles_csv, with --out the same folder:
// the run would overwrite (or, without "csv", remove) the file it reads.
TEST(SimCommand, a_run_never_replaces_its_own_particle_file) {
  TempDir dir;
  write(dir / "scene.json", kScene);
  write(dir / "spheres.csv", "x,y,z,radius\n0,0,0.00101,0.001\n");
  ASSERT_EQ(run_shearlab(sim(dir / "scene.json", dir / "out")).exit_code, 0);
  std::string again = kScene;
  again.replace(again.find("\"spheres.csv\""), 13, "\"out/final_particles.csv\"");
  for (const char* csv : {"true", "false"}) {
    std::string scene = again;
    scene.replace(scene.find("\"csv\": true"), 11, std::string("\"csv\": ") + csv);
    write(dir / "again.json", scene);
    const auto before = folder(dir / "out");
    const auto r = run_shearlab(sim(dir / "again.json", dir / "out"));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("holds final_particles.csv, which is this run's input"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
    EXPECT_EQ(folder(dir / "out"), before) << "csv " << csv;
  }
  // Into another folder it reads back as the particles of the next run.
  EXPECT_EQ(run_shearlab(sim(dir / "again.json", dir / "next")).exit_code, 0);
}

// A write that fails (here onto a full device) is a runtime failure naming the file, and
// the partial file is not renamed onto the final name.
TEST(SimCommand, a_failed_write_of_an_output_is_exit_code_1_naming_the_file) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no full device to write to";
  for (const char* name : {"summary.json", "series.csv", "final_particles.csv", "scene.xmf"}) {
    TempDir dir;
    write(dir / "scene.json", kScene);
    write(dir / "spheres.csv", "x,y,z,radius\n0,0,0.00101,0.001\n");
    std::filesystem::create_directories(dir / "out");
    const auto partial = dir / "out" / (std::string(name) + ".partial");
    std::filesystem::create_symlink("/dev/full", partial);
    const auto r = run_shearlab(sim(dir / "scene.json", dir / "out"));
    EXPECT_EQ(r.exit_code, 1) << name << ": " << r.output;
    EXPECT_NE(r.output.find("cannot write " + (dir / "out" / name).string()), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "out" / name)) << name;
    EXPECT_FALSE(std::filesystem::is_symlink(partial)) << name;
  }
}

namespace {

// The times of the frames an XDMF sidecar lists, as written.
std::vector<std::string> xdmf_times(const std::filesystem::path& xmf) {
  const std::string text = slurp(xmf);
  std::vector<std::string> out;
  const std::string tag = "<Time Value=\"";
  for (auto at = text.find(tag); at != std::string::npos; at = text.find(tag, at + 1)) {
    const auto from = at + tag.size();
    out.push_back(text.substr(from, text.find('"', from) - from));
  }
  return out;
}

// A periodic specimen of a few dozen grains, sheared to 2 % in about a second.
const char* kSmallTest = R"({"test_id": "SMALL-PSS", "protocol": "periodic_simple_shear",
  "specimen": {"length_mm": 8, "height_mm": 8, "thickness_dmax": 2.4, "e0": 0.75},
  "consolidation": {"sigma_z0_kPa": 200},
  "shear": {"inertial_number_max": 1e-2, "gamma_max": 0.02},
  "numerics": {"output_points": 10, "snapshot_gammas": [0.0, 0.01, 0.02]}})";

}  // namespace

// scene.h5 opens in ParaView through scene.xmf: every frame, its time as stored (every digit).
TEST(SimCommand, a_scene_run_writes_an_xdmf_sidecar_of_its_frames) {
  TempDir dir;
  write(dir / "scene.json", kScene);
  write(dir / "spheres.csv", "x,y,z,radius\n0,0,0.00101,0.001\n0.003,0,0.00102,0.001\n");
  ASSERT_EQ(run_shearlab(sim(dir / "scene.json", dir / "out")).exit_code, 0);
  const std::string xml = slurp(dir / "out" / "scene.xmf");
  for (const char* item : {"scene.h5:/frames/0010/position", "scene.h5:/frames/0010/velocity",
                           "scene.h5:/frames/0000/angular_velocity", "scene.h5:/particles/radius",
                           "scene.h5:/particles/mu_r", "CollectionType=\"Temporal\"", "TopologyType=\"Polyvertex\"",
                           "Dimensions=\"2 3\"", "</Xdmf>"})
    EXPECT_NE(xml.find(item), std::string::npos) << item;
  const auto times = xdmf_times(dir / "out" / "scene.xmf");
  ASSERT_EQ(times.size(), 11u);
  shearlab::engine::io::Hdf5File h5((dir / "out" / "scene.h5").string(), shearlab::engine::io::Hdf5File::Mode::read);
  for (std::size_t i = 0; i < times.size(); ++i) {
    char group[32];
    std::snprintf(group, sizeof group, "/frames/%04zu", i);
    EXPECT_EQ(std::stod(times[i]), h5.attribute_double(group, "time_s")) << group;
  }
  // Without snapshots there are no frames, and no sidecar of an earlier run is left behind.
  std::string plain = kScene;
  plain.replace(plain.find("\"csv\": true"), 11, "\"csv\": true, \"snapshots\": false");
  write(dir / "scene.json", plain);
  ASSERT_EQ(run_shearlab(sim(dir / "scene.json", dir / "out")).exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "scene.xmf"));
}

// A scene and a test both keep summary.json and checkpoint.h5 in their folder: neither may
// run into the other's folder, nor continue the other's checkpoint.
TEST(SimCommand, scenes_and_tests_refuse_each_others_output_folders) {
  TempDir dir;
  write(dir / "scene.json", kScene);
  write(dir / "spheres.csv", "x,y,z,radius\n0,0,0.00101,0.001\n");
  write(dir / "test.json", kSmallTest);
  // A test's results (only their names matter here).
  std::filesystem::create_directories(dir / "test_out");
  write(dir / "test_out" / "test.h5", "");
  write(dir / "test_out" / "summary.json", "{\"test_id\": \"SMALL-PSS\"}\n");
  auto before = folder(dir / "test_out");
  auto r = run_shearlab(sim(dir / "scene.json", dir / "test_out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("holds the outputs of a test (a test spec) (test.h5)"), std::string::npos) << r.output;
  EXPECT_EQ(folder(dir / "test_out"), before);
  // A test's checkpoint, told apart by its /test_run group.
  std::filesystem::create_directories(dir / "test_cp");
  {
    shearlab::engine::io::Hdf5File cp((dir / "test_cp" / "checkpoint.h5").string(),
                                      shearlab::engine::io::Hdf5File::Mode::create);
    cp.ensure_group("/test_run");
  }
  before = folder(dir / "test_cp");
  r = run_shearlab(sim(dir / "scene.json", dir / "test_cp"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("holds the outputs of a test (a test spec) (checkpoint.h5)"), std::string::npos) << r.output;
  EXPECT_EQ(folder(dir / "test_cp"), before);
  // A scene's checkpoint and partial results, then a test spec.
  ASSERT_EQ(run_shearlab(sim(dir / "scene.json", dir / "scene_out", " --stop-after-steps 5000")).exit_code, 0);
  before = folder(dir / "scene_out");
  r = run_shearlab(sim(dir / "test.json", dir / "scene_out", " --quiet"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("holds the outputs of a scene run (scene.h5.partial, checkpoint.h5)"), std::string::npos)
      << r.output;
  EXPECT_EQ(folder(dir / "scene_out"), before);
}

// A listed strain equal to gamma_max is the final state's: one snapshot of it, not two with
// one time; and test.xmf gives each snapshot's time with every digit of its HDF5 attribute.
TEST(SimCommand, a_test_snapshots_its_final_state_once_and_its_sidecar_keeps_every_digit) {
  TempDir dir;
  write(dir / "test.json", kSmallTest);
  const auto r = run_shearlab(sim(dir / "test.json", dir / "out", " --quiet"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto times = xdmf_times(dir / "out" / "test.xmf");
  ASSERT_EQ(times.size(), 3u);  // gamma 0, 0.01 and 0.02 = gamma_max
  shearlab::engine::io::Hdf5File h5((dir / "out" / "test.h5").string(), shearlab::engine::io::Hdf5File::Mode::read);
  EXPECT_FALSE(h5.exists("/snapshots/0003"));
  for (std::size_t i = 0; i < times.size(); ++i) {
    char group[32];
    std::snprintf(group, sizeof group, "/snapshots/%04zu", i);
    EXPECT_EQ(std::stod(times[i]), h5.attribute_double(group, "time_s")) << group;
  }
  EXPECT_NE(times[1], times[2]);
}

// --threads is an option of the command line, and named so when it is out of range.
TEST(SimCommand, threads_out_of_range_is_named_as_a_command_line_option) {
  TempDir dir;
  write(dir / "test.json", kSmallTest);
  const auto r = run_shearlab(sim(dir / "test.json", dir / "out", " --threads -3 --quiet"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("command line: --threads: must be an integer in [0, 1024]"), std::string::npos) << r.output;
}

// A test's summary.json and test.xmf are written whole or not at all, like a scene's outputs.
TEST(SimCommand, a_failed_write_of_a_tests_output_is_exit_code_1_naming_the_file) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no full device to write to";
  for (const char* name : {"summary.json", "test.xmf"}) {
    TempDir dir;
    write(dir / "test.json", kSmallTest);
    std::filesystem::create_directories(dir / "out");
    const auto partial = dir / "out" / (std::string(name) + ".partial");
    std::filesystem::create_symlink("/dev/full", partial);
    const auto r = run_shearlab(sim(dir / "test.json", dir / "out", " --quiet"));
    EXPECT_EQ(r.exit_code, 1) << name << ": " << r.output;
    EXPECT_NE(r.output.find("cannot write " + (dir / "out" / name).string()), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "out" / name)) << name;
  }
}

// The schema, the docs and the apparatus give specimen.e0 one range.
TEST(SimCommand, a_test_specs_e0_below_random_close_packing_is_refused_with_the_range) {
  TempDir dir;
  std::string spec = kSmallTest;
  spec.replace(spec.find("\"e0\": 0.75"), 10, "\"e0\": 0.4");
  write(dir / "test.json", spec);
  const auto r = run_shearlab(sim(dir / "test.json", dir / "out", " --quiet"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("specimen.e0: 0.4 is outside [0.5, 2)"), std::string::npos) << r.output;
}
