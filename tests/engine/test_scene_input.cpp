// `shearlab sim SCENE.json`: bad input in the scene file, its particle CSV or the command
// line ends with exit code 2 and a message naming the file, the field and the allowed
// range; the engine's own final_particles.csv reads back whole (docs/scene-format.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

using shearlab::test::CommandResult;
using shearlab::test::run_shearlab;
using shearlab::test::TempDir;

namespace {

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

CommandResult sim(const std::filesystem::path& scene, const std::filesystem::path& out,
                  const std::string& extra = "") {
  return run_shearlab("sim '" + scene.string() + "' --out '" + out.string() + "'" + extra);
}

// Exit code 2 and every one of `parts` (file, field, range) in the message.
void expect_input_error(const CommandResult& r, const std::vector<std::string>& parts) {
  EXPECT_EQ(r.exit_code, 2) << r.output;
  for (const auto& part : parts)
    EXPECT_NE(r.output.find(part), std::string::npos) << "'" << part << "' in: " << r.output;
}

// A free sphere, its particles from p.csv; short enough to take well under a second.
const char* kCsvScene = R"({"name": "from csv", "particles_csv": "p.csv", "duration_s": 1e-4})";

// Runs kCsvScene on the given p.csv.
CommandResult sim_csv(const TempDir& dir, const std::string& csv) {
  write(dir / "scene.json", kCsvScene);
  write(dir / "p.csv", csv);
  return sim(dir / "scene.json", dir / "out");
}

// A one-sphere scene with the given "contact" object.
CommandResult sim_contact(const TempDir& dir, const std::string& contact) {
  write(dir / "scene.json", R"({"contact": )" + contact + R"(,
    "particles": [{"position_m": [0, 0, 0], "radius_m": 0.001}], "duration_s": 1e-4})");
  return sim(dir / "scene.json", dir / "out");
}

// The cells of column `name` of a CSV file with a header, one per row.
std::vector<std::string> column(const std::filesystem::path& csv, const std::string& name) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  auto cells = [](const std::string& text) {
    std::vector<std::string> out;
    std::stringstream row(text);
    for (std::string cell; std::getline(row, cell, ',');) out.push_back(cell);
    return out;
  };
  const auto header = cells(line);
  const std::size_t k = std::find(header.begin(), header.end(), name) - header.begin();
  std::vector<std::string> out;
  while (std::getline(in, line)) {
    const auto row = cells(line);
    out.push_back(k < row.size() ? row[k] : "(none)");
  }
  return out;
}

}  // namespace

TEST(SceneInput, csv_unknown_column_is_refused_naming_file_line_column_and_the_known_columns) {
  TempDir dir;
  const auto r = sim_csv(dir, "x,y,z,radius,desnity\n0,0,0,0.001,1000\n");
  expect_input_error(r, {"p.csv", "line 1, column desnity", "unknown column",
                         "id,x,y,z,radius,density,mu_r,sphericity,vx,vy,vz,wx,wy,wz"});
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "scene.h5"));
}

TEST(SceneInput, csv_repeated_header_column_is_refused) {
  TempDir dir;
  const auto r = sim_csv(dir, "x,y,z,radius,radius\n0,0,0,0.001,0.5\n");
  expect_input_error(r, {"p.csv", "line 1, column radius", "twice"});
}

TEST(SceneInput, csv_row_with_more_cells_than_the_header_is_refused) {
  TempDir dir;
  const auto r = sim_csv(dir, "# a comment\nx,y,z,radius\n0,0,0,0.001\n0,0,0.01,0.001,5\n");
  expect_input_error(r, {"p.csv", "line 4", "5 cells", "header only 4"});
}

TEST(SceneInput, csv_values_get_the_ranges_of_the_json_fields) {
  struct Case {
    const char* column;
    const char* value;
    const char* range;  // as the message states it
  };
  const Case cases[] = {{"radius", "1e200", "must be in (0, 1000]"},
                        {"radius", "0", "must be in (0, 1000]"},
                        {"density", "1e30", "must be in (0, 1e+06]"},
                        {"density", "inf", "must be finite"},
                        {"mu_r", "1e300", "must be in [0, 100]"},
                        {"mu_r", "-5", "must be in [0, 100]"},
                        {"sphericity", "5", "must be in (0, 1]"},
                        {"sphericity", "0", "must be in (0, 1]"},
                        {"x", "nan", "must be finite"},
                        {"vx", "inf", "must be finite"},
                        {"wz", "-nan", "must be finite"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.column) + " = " + c.value);
    TempDir dir;
    // The column under test last, after the required ones; line 2 good, line 3 bad.
    const std::string col = c.column;
    const std::string others = col == "x"        ? "y,z,radius"
                               : col == "radius" ? "x,y,z"
                                                 : "x,y,z,radius";
    const std::string values = col == "x" ? "0,0,0.001" : col == "radius" ? "0,0,0" : "0,0,0,0.001";
    const auto r =
        sim_csv(dir, others + "," + col + "\n" + values + ",0.5\n" + values + "," + c.value + "\n");
    expect_input_error(r, {"p.csv", std::string("line 3, column ") + c.column, c.range,
                           std::string("'") + c.value + "'"});
  }
}

TEST(SceneInput, csv_id_must_be_an_integer_in_range) {
  for (const char* id : {"3.9", "-7", "nan", "1e30"}) {
    SCOPED_TRACE(id);
    TempDir dir;
    const auto r = sim_csv(dir, std::string("id,x,y,z,radius\n") + id + ",0,0,0,0.001\n");
    expect_input_error(
        r, {"p.csv", "line 2, column id", "must be an integer in [0, 9000000000000000]"});
  }
}

TEST(SceneInput, csv_with_a_byte_order_mark_is_read) {
  TempDir dir;
  const auto r = sim_csv(dir, "\xEF\xBB\xBFx,y,z,radius\n0,0,0,0.001\n");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(SceneInput, final_particles_csv_reads_back_with_its_angular_velocity) {
  TempDir dir;
  // Two free spheres far apart: nothing acts on them, so each keeps its spin exactly.
  write(dir / "first.json", R"({"name": "spinning",
    "particles": [{"position_m": [0, 0, 0], "radius_m": 0.001, "angular_velocity_rad_s": [0, 0, 100], "id": 4},
                  {"position_m": [0.1, 0, 0], "radius_m": 0.002, "rolling_friction": 0.25,
                   "velocity_m_s": [0.5, 0, 0], "angular_velocity_rad_s": [30, -20.5, 0.125], "id": 9}],
    "duration_s": 1e-4, "output": {"csv": true}})");
  const auto first = sim(dir / "first.json", dir / "a");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_EQ(column(dir / "a" / "final_particles.csv", "wz"),
            (std::vector<std::string>{"100", "0.125"}));

  write(dir / "second.json", R"({"name": "spinning, again",
    "particles_csv": "a/final_particles.csv", "duration_s": 1e-4, "output": {"csv": true}})");
  const auto second = sim(dir / "second.json", dir / "b");
  ASSERT_EQ(second.exit_code, 0) << second.output;
  for (const char* c : {"id", "radius", "mu_r", "vx", "wx", "wy", "wz"}) {
    SCOPED_TRACE(c);
    EXPECT_EQ(column(dir / "a" / "final_particles.csv", c),
              column(dir / "b" / "final_particles.csv", c));
  }
  EXPECT_EQ(column(dir / "b" / "final_particles.csv", "wy"),
            (std::vector<std::string>{"0", "-20.5"}));
}

TEST(SceneInput, given_stiffnesses_under_the_deformability_rule_are_refused) {
  for (const char* field : {"kn_N_m", "ks_N_m"}) {
    SCOPED_TRACE(field);
    TempDir dir;
    // "stiffness" left out: deformability is the default.
    const auto r = sim_contact(dir, std::string(R"({")") + field + R"(": 1e5})");
    expect_input_error(r, {"scene.json", std::string("contact.") + field, "\"given\" only"});
  }
}

TEST(SceneInput, deformability_fields_under_the_given_rule_are_refused) {
  for (const char* field : {"e_star_Pa", "kratio"}) {
    SCOPED_TRACE(field);
    TempDir dir;
    const auto r =
        sim_contact(dir, std::string(R"({"stiffness": "given", "kn_N_m": 1e5, "ks_N_m": 5e4, ")") +
                             field + R"(": 2})");
    expect_input_error(r,
                       {"scene.json", std::string("contact.") + field, "\"deformability\" only"});
  }
}

TEST(SceneInput, given_rule_requires_both_stiffnesses_and_ks_may_be_zero) {
  {
    TempDir dir;
    const auto r = sim_contact(dir, R"({"stiffness": "given", "kn_N_m": 1e5})");
    expect_input_error(r, {"scene.json: contact.ks_N_m", "is required", "[0, inf)"});
  }
  {
    TempDir dir;
    const auto r = sim_contact(dir, R"({"stiffness": "given", "ks_N_m": 5e4})");
    expect_input_error(r, {"scene.json: contact.kn_N_m", "is required", "(0, inf)"});
  }
  {
    TempDir dir;
    const auto r = sim_contact(dir, R"({"stiffness": "given", "kn_N_m": 0, "ks_N_m": 5e4})");
    expect_input_error(r, {"scene.json: contact.kn_N_m", "must be in (0, inf]"});
  }
  {
    TempDir dir;  // no shear spring: a legitimate (frictionless-like) contact
    const auto r = sim_contact(dir, R"({"stiffness": "given", "kn_N_m": 1e5, "ks_N_m": 0})");
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
}

TEST(SceneInput, json_number_out_of_range_of_a_double_is_bad_input_naming_the_file) {
  TempDir dir;
  write(dir / "scene.json",
        R"({"particles": [{"position_m": [0, 0, 0], "radius_m": 1e999}], "duration_s": 1e-4})");
  const auto r = sim(dir / "scene.json", dir / "out");
  expect_input_error(r, {"scene.json", "not valid JSON", "1e999"});
}

TEST(SceneInput, spec_path_that_is_a_folder_is_bad_input) {
  TempDir dir;
  std::filesystem::create_directory(dir / "scene.json");
  const auto r = sim(dir / "scene.json", dir / "out");
  expect_input_error(r, {"scene.json", "not a file"});
}

TEST(SceneInput, out_naming_an_existing_file_is_refused_and_the_file_left_as_it_was) {
  TempDir dir;
  write(dir / "scene.json",
        R"({"particles": [{"position_m": [0, 0, 0], "radius_m": 0.001}], "duration_s": 1e-4})");
  write(dir / "results", "precious\n");
  for (const auto& out : {dir / "results", dir / "results" / "sub"}) {
    SCOPED_TRACE(out.string());
    const auto r = sim(dir / "scene.json", out);
    expect_input_error(r, {"--out", "is a file"});
    EXPECT_EQ(slurp(dir / "results"), "precious\n");
  }
}

TEST(SceneInput, threads_and_particle_id_must_be_integers) {
  {
    TempDir dir;
    write(dir / "scene.json", R"({"numerics": {"threads": 1.7},
      "particles": [{"position_m": [0, 0, 0], "radius_m": 0.001}], "duration_s": 1e-4})");
    const auto r = sim(dir / "scene.json", dir / "out");
    expect_input_error(
        r, {"scene.json: numerics.threads", "must be an integer in [0, 1024], got 1.7"});
  }
  {
    TempDir dir;
    write(dir / "scene.json",
          R"({"particles": [{"position_m": [0, 0, 0], "radius_m": 0.001, "id": 3.9}],
      "duration_s": 1e-4})");
    const auto r = sim(dir / "scene.json", dir / "out");
    expect_input_error(
        r, {"scene.json: particles[0].id", "must be an integer in [0, 9000000000000000], got 3.9"});
  }
  {
    TempDir dir;  // 2.0 is a whole number, written as a real
    write(dir / "scene.json", R"({"numerics": {"threads": 2.0},
      "particles": [{"position_m": [0, 0, 0], "radius_m": 0.001, "id": 3}], "duration_s": 1e-4})");
    const auto r = sim(dir / "scene.json", dir / "out");
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
}

TEST(SceneInput, stop_after_steps_must_be_a_whole_number_of_steps) {
  TempDir dir;
  write(dir / "scene.json",
        R"({"particles": [{"position_m": [0, 0, 0], "radius_m": 0.001}], "duration_s": 1e-4})");
  for (const char* n : {"-1", "99999999999999999999999", "1.5"}) {
    SCOPED_TRACE(n);
    const auto r = sim(dir / "scene.json", dir / "out", std::string(" --stop-after-steps ") + n);
    expect_input_error(r, {"--stop-after-steps", "whole number of steps"});
    EXPECT_FALSE(std::filesystem::exists(dir / "out" / "scene.h5"));
  }
}

// A key given twice would silently keep its last value.
TEST(SceneInput, a_key_given_twice_is_refused) {
  TempDir dir;
  write(dir / "scene.json", R"({"particles": [{"position_m": [0, 0, 0], "radius_m": 0.001}],
    "duration_s": 1e-4, "duration_s": 1})");
  expect_input_error(sim(dir / "scene.json", dir / "out"), {"scene.json", "duration_s", "given twice"});
}

// A position on a periodic axis is wrapped into the box; one beyond a box length outside
// it is refused, naming the particle and the range.
TEST(SceneInput, a_particle_far_outside_a_periodic_box_is_refused) {
  TempDir dir;
  write(dir / "scene.json", R"({"box": {"lo_m": [0, 0, 0], "hi_m": [0.01, 0.01, 0.01], "periodic": [true, true, true]},
    "particles": [{"position_m": [0.005, 0.005, 0.005], "radius_m": 0.001},
                  {"position_m": [0.005, 0.005, 1e12], "radius_m": 0.001}], "duration_s": 1e-4})");
  expect_input_error(sim(dir / "scene.json", dir / "out"),
                     {"scene.json", "particles[1].position_m", "z must be in [-0.01, 0.02]", "got 1e+12"});
  // Just outside (a generator's rounding, or a particle placed across the boundary) is wrapped.
  write(dir / "near.json", R"({"box": {"lo_m": [0, 0, 0], "hi_m": [0.01, 0.01, 0.01], "periodic": [true, true, true]},
    "particles": [{"position_m": [0.005, 0.005, 0.0101], "radius_m": 0.001}], "duration_s": 1e-4})");
  EXPECT_EQ(sim(dir / "near.json", dir / "near").exit_code, 0);
}

// The series is kept in memory until the end: a million records at most.
TEST(SceneInput, more_than_a_million_records_are_refused) {
  TempDir dir;
  write(dir / "scene.json", R"({"particles": [{"position_m": [0, 0, 0], "radius_m": 0.001}],
    "duration_s": 1000, "output": {"interval_s": 1e-4}})");
  expect_input_error(sim(dir / "scene.json", dir / "out"), {"scene.json", "output.interval_s", "at most 1e+06"});
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "scene.h5.partial"));
}

// null is not a default: a field given as null is refused by its type, with its range.
TEST(SceneInput, null_is_refused_for_every_field_not_read_as_its_default) {
  TempDir dir;
  expect_input_error(sim_contact(dir, R"({"friction": null})"),
                     {"scene.json", "contact.friction", "must be a number in [0, 10], got null"});
  write(dir / "scene.json", R"({"particles": [{"position_m": [0, 0, 0], "radius_m": null}], "duration_s": 1e-4})");
  expect_input_error(sim(dir / "scene.json", dir / "out"), {"particles[0].radius_m", "got null"});
  write(dir / "scene.json", R"({"numerics": null, "particles": [{"position_m": [0, 0, 0], "radius_m": 0.001}],
                                "duration_s": 1e-4})");
  expect_input_error(sim(dir / "scene.json", dir / "out"), {"numerics", "must be an object, got null"});
  write(dir / "scene.json", R"({"particles": [{"position_m": [0, 0, 0], "radius_m": 0.001}], "duration_s": 1e-4,
                                "output": {"csv": null}})");
  expect_input_error(sim(dir / "scene.json", dir / "out"), {"output.csv", "must be true or false, got null"});
}

// A timestep longer than the whole run would give one step past the end, or none at all.
TEST(SceneInput, a_duration_shorter_than_one_timestep_is_refused_naming_both) {
  TempDir dir;
  const std::string sphere = R"("particles": [{"position_m": [0, 0, 0], "radius_m": 0.001}])";
  write(dir / "scene.json", "{\"numerics\": {\"density_scaling\": 1e12}, " + sphere + ", \"duration_s\": 0.001}");
  expect_input_error(sim(dir / "scene.json", dir / "out"), {"scene.json: duration_s:", "must be at least one timestep", "got 0.001"});
  write(dir / "scene.json", "{\"contact\": {\"e_star_Pa\": 1e-300}, " + sphere + ", \"duration_s\": 0.001}");
  expect_input_error(sim(dir / "scene.json", dir / "out"), {"scene.json: duration_s:", "must be at least one timestep"});
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "scene.h5"));
}

// Records further apart than the run is long would give only the first and the last.
TEST(SceneInput, an_output_interval_longer_than_the_duration_is_refused) {
  TempDir dir;
  write(dir / "scene.json", R"({"particles": [{"position_m": [0, 0, 0], "radius_m": 0.001}], "duration_s": 0.001,
                                "output": {"interval_s": 0.002}})");
  expect_input_error(sim(dir / "scene.json", dir / "out"), {"scene.json: output.interval_s:", "[0, 0.001]", "got 0.002"});
}

// The path of a key given twice, not its name alone (friction is in many objects).
TEST(SceneInput, a_key_given_twice_is_named_by_its_json_path) {
  TempDir dir;
  write(dir / "scene.json", R"({"particles": [{"position_m": [0, 0, 0], "radius_m": 0.001}],
    "walls": [{"point_m": [0, 0, -1], "normal": [0, 0, 1]},
              {"point_m": [0, 0, -1], "normal": [0, 0, 1], "friction": 0.2, "friction": 0.3}],
    "duration_s": 1e-4})");
  expect_input_error(sim(dir / "scene.json", dir / "out"), {"scene.json: walls[1].friction: given twice"});
}

TEST(SceneInput, an_out_folder_that_cannot_be_created_is_bad_input_naming_out) {
  TempDir dir;
  write(dir / "scene.json", R"({"particles": [{"position_m": [0, 0, 0], "radius_m": 0.001}], "duration_s": 1e-4})");
  expect_input_error(sim(dir / "scene.json", "/proc/shearlab-no-such-folder"),
                     {"command line: --out: cannot create the folder '/proc/shearlab-no-such-folder'"});
}

TEST(SceneInput, a_checkpoint_that_is_not_one_is_refused_with_advice) {
  TempDir dir;
  write(dir / "scene.json", R"({"particles": [{"position_m": [0, 0, 0], "radius_m": 0.001}], "duration_s": 1e-4})");
  std::filesystem::create_directories(dir / "out");
  write(dir / "out" / "checkpoint.h5", "not an HDF5 file\n");
  write(dir / "out" / "scene.h5.partial", "");
  expect_input_error(sim(dir / "scene.json", dir / "out"),
                     {"checkpoint.h5: is not a readable checkpoint", "remove it to start the run afresh"});
}

TEST(SceneInput, a_wall_rolling_friction_error_shows_the_value_given) {
  TempDir dir;
  write(dir / "scene.json", R"({"particles": [{"position_m": [0, 0, 0.001], "radius_m": 0.001}],
    "walls": [{"point_m": [0, 0, 0], "normal": [0, 0, 1], "rolling_friction": -2}], "duration_s": 1e-4})");
  expect_input_error(sim(dir / "scene.json", dir / "out"), {"walls[0].rolling_friction", "got -2"});
}
