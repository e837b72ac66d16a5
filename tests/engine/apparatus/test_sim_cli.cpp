#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

using nlohmann::json;
using shearlab::test::run_shearlab;
using shearlab::test::TempDir;

namespace {

// A test-sized drained test: 14 x 10 mm, fast shear, 8 % strain.
json small_spec() {
  return json::parse(R"({
    "test_id": "cli-small", "protocol": "drained_monotonic",
    "specimen": {"length_mm": 14, "height_mm": 10, "e0": 0.70},
    "consolidation": {"sigma_z0_kPa": 200},
    "shear": {"gamma_max": 0.08, "inertial_number_max": 1e-2},
    "numerics": {"output_points": 20, "snapshot_gammas": [0.0, 0.04]}
  })");
}

std::string write(const TempDir& dir, const json& spec) {
  const auto path = dir / "spec.json";
  std::ofstream(path) << spec.dump(2);
  return path.string();
}

json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

void expect_input_error(const json& spec, const std::string& field) {
  TempDir dir;
  const auto r = run_shearlab("sim '" + write(dir, spec) + "' --out '" + (dir / "out").string() + "' --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(field), std::string::npos) << r.output;
}

}  // namespace

TEST(SimTest, bad_input_is_an_error_naming_the_field) {
  auto spec = small_spec();
  spec["specimen"]["e0"] = 0.4;  // denser than any packing of spheres
  expect_input_error(spec, "specimen.e0");
  spec = small_spec();
  spec["psd"] = json::parse(R"({"kind": "table", "d_mm": [1, 1.5, 2], "passing": [0, 0.7, 0.6]})");
  expect_input_error(spec, "psd.passing");
  spec["psd"]["passing"] = {0.0, 0.5, 0.9};  // does not end at 100 %
  expect_input_error(spec, "psd.passing");
  spec = small_spec();
  spec["specimen"]["thickness_dmax"] = 2.1;  // under 2.4: no room for the skin
  expect_input_error(spec, "specimen.thickness_dmax");
  spec = small_spec();
  spec["protocol"] = "undrained_cyclic";
  spec["shear"]["csr"] = 0.0;
  expect_input_error(spec, "shear.csr");
  spec = small_spec();
  spec["consolidation"]["sigma_z0_kPa"] = -100;
  expect_input_error(spec, "consolidation.sigma_z0_kPa");
  spec = small_spec();
  spec["specimen"]["colour"] = "grey";
  expect_input_error(spec, "specimen.colour");
  spec = small_spec();
  spec["material"]["plate_roughness"] = "sandpaper";  // allowed: flat, glued_grains
  expect_input_error(spec, "material.plate_roughness");
  spec["material"]["plate_roughness"] = "glued_grains";  // read, then refused without plates
  spec["protocol"] = "periodic_drained_simple_shear";
  expect_input_error(spec, "material.plate_roughness");
  spec = small_spec();
  spec["stop"]["failure_line_tan_phi"] = 0.0;  // allowed (0, 5]
  expect_input_error(spec, "stop.failure_line_tan_phi");
}

TEST(SimTest, the_failure_line_is_the_specs) {
  // The summary reports the spec's tan(phi), and a cyclic test stopped by the failure_line
  // criterion uses it: at 0.1, below CSR 0.12, the path crosses it in the first quarter
  // cycle (|tau| / sigma'_z reaches the CSR at the load's first peak); at the default 0.6
  // this dense specimen would not reach it in a cycle (its r_u stays under 0.1).
  TempDir dir;
  auto cyclic = json::parse(R"({
    "test_id": "cli-cyclic", "protocol": "undrained_cyclic",
    "specimen": {"length_mm": 14, "height_mm": 10, "e0": 0.75},
    "consolidation": {"sigma_z0_kPa": 200},
    "shear": {"csr": 0.12, "n_cycles_max": 1, "inertial_number_max": 1e-2},
    "stop": {"liquefaction": "failure_line", "failure_line_tan_phi": 0.1},
    "numerics": {"output_points": 40}
  })");
  const auto out = dir / "cyclic";
  const auto r = run_shearlab("sim '" + write(dir, cyclic) + "' --out '" + out.string() + "' --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json s = read_json(out / "summary.json");
  EXPECT_DOUBLE_EQ(s["failure_line_tan_phi"].get<double>(), 0.1);
  EXPECT_NE(s["stop_reason"].get<std::string>().find("failure_line"), std::string::npos) << s.dump();
  ASSERT_FALSE(s["n_liq"]["failure_line"].is_null()) << s.dump();
  EXPECT_LT(s["n_liq"]["failure_line"].get<double>(), 0.3);
}

TEST(SimTest, writes_test_h5_xdmf_summary_and_progress) {
  TempDir dir;
  const auto out = dir / "out";
  const auto r = run_shearlab("sim '" + write(dir, small_spec()) + "' --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("uniform by mass"), std::string::npos);  // the PSD assumption is said
  EXPECT_TRUE(std::filesystem::exists(out / "test.h5"));
  EXPECT_TRUE(std::filesystem::exists(out / "test.xmf"));
  EXPECT_FALSE(std::filesystem::exists(out / "checkpoint.h5"));
  const json s = read_json(out / "summary.json");
  for (const char* key : {"test_id", "protocol", "spec_hash", "engine_version", "n_particles", "steps", "wall_time_s",
                          "threads", "e0", "sigma_z0_kPa", "csr", "density_scaling", "local_damping", "timestep_s",
                          "max_inertial_number", "inertial_limit_exceeded", "final", "peak", "critical", "n_liq"})
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_EQ(s["test_id"], "cli-small");
  EXPECT_NEAR(s["final"]["gamma"].get<double>(), 0.08, 0.002);
  EXPECT_NEAR(s["sigma_z0_kPa"].get<double>(), 200.0, 2.0);
  EXPECT_TRUE(s["n_liq"].contains("gamma_da_7.5"));
  EXPECT_EQ(s["spec_hash"].get<std::string>().size(), 64u);
  const json p = read_json(out / "progress.json");
  EXPECT_EQ(p["phase"], "done");
  EXPECT_EQ(p["fraction"], 1.0);
}
