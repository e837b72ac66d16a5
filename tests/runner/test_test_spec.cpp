// The test-spec schema: validation with JSON paths and ranges, default filling, hashing.
#include <gtest/gtest.h>

#include <fstream>

#include "core/errors.h"
#include "runner/sha256.h"
#include "runner/spec_schema.h"
#include "runner/test_spec.h"
#include "tests/support/temp_dir.h"

using nlohmann::json;
using namespace shearlab::runner;

namespace {

json minimal_cyclic() {
  return json::parse(R"({"test_id": "DEM-CSS-U-200-012", "protocol": "undrained_cyclic",
                         "specimen": {"e0": 0.74}, "consolidation": {"sigma_z0_kPa": 200},
                         "shear": {"csr": 0.12}})");
}

std::vector<SpecIssue> issues_of(const json& partial) {
  std::vector<SpecIssue> issues;
  resolve_test_spec(partial, ResolveOptions{}, issues);
  return issues;
}

}  // namespace

TEST(Sha256, matches_the_fips_180_test_vectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, of_a_file_equals_that_of_its_bytes) {
  shearlab::test::TempDir dir;
  const std::string bytes(200000, 'x');
  std::ofstream(dir / "f.bin", std::ios::binary) << bytes;
  EXPECT_EQ(sha256_file_hex(dir / "f.bin"), sha256_hex(bytes));
}

TEST(TestSpec, fills_every_default_of_the_contract) {
  const auto spec = resolve_test_spec(minimal_cyclic(), "spec.json");
  EXPECT_EQ(spec["material"]["friction"], 0.575);
  EXPECT_EQ(spec["material"]["rolling_friction"], "sphericity");
  EXPECT_EQ(spec["psd"]["kind"], "uniform_by_mass");
  EXPECT_EQ(spec["psd"]["d_max_mm"], 2.0);
  EXPECT_FALSE(spec["psd"].contains("d_mm"));  // only for kind table
  EXPECT_EQ(spec["shear"]["n_cycles_max"], 50);
  EXPECT_TRUE(spec["shear"]["period_s"].is_null());
  EXPECT_EQ(spec["numerics"]["snapshot_cycles"], json::array({0, 1, 5}));
  EXPECT_EQ(spec["stop"]["liquefaction"], "gamma_da_7.5");
  EXPECT_EQ(spec["seed"], 1);
  // resolving a resolved spec changes nothing
  EXPECT_EQ(resolve_test_spec(spec, "spec.json"), spec);
}

TEST(TestSpec, out_of_range_value_names_its_path_and_the_allowed_range) {
  auto partial = minimal_cyclic();
  partial["shear"]["csr"] = 1.4;
  const auto issues = issues_of(partial);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].path, "shear.csr");
  EXPECT_EQ(issues[0].message, "1.4 is outside (0, 1)");
  try {
    resolve_test_spec(partial, "campaign.json");
    FAIL() << "no error";
  } catch (const shearlab::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "campaign.json: shear.csr: 1.4 is outside (0, 1)");
  }
}

TEST(TestSpec, reports_every_problem_not_only_the_first) {
  auto partial = minimal_cyclic();
  partial["shear"]["csr"] = "high";
  partial["material"]["friction"] = -1;
  partial["materia"] = json::object();
  partial["numerics"] = {{"output_points", 5.5}, {"snapshot_gammas", {0.0, -0.1}}};
  partial.erase("consolidation");
  const auto issues = issues_of(partial);
  std::set<std::string> paths;
  for (const auto& i : issues) paths.insert(i.path);
  EXPECT_EQ(paths, (std::set<std::string>{"shear.csr", "material.friction", "materia",
                                          "numerics.output_points", "numerics.snapshot_gammas[1]",
                                          "consolidation.sigma_z0_kPa"}));
}

TEST(TestSpec, unknown_fields_are_errors_at_every_level) {
  auto partial = minimal_cyclic();
  partial["shear"]["cssr"] = 0.1;
  partial["colour"] = "red";
  const auto issues = issues_of(partial);
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_EQ(issues[0].path, "colour");
  EXPECT_EQ(issues[0].message, "unknown field");
  EXPECT_EQ(issues[1].path, "shear.cssr");
}

TEST(TestSpec, conditional_fields_follow_their_kind) {
  auto partial = minimal_cyclic();
  partial["protocol"] = "drained_monotonic";  // csr is only for cyclic tests
  auto issues = issues_of(partial);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].path, "shear.csr");
  partial = minimal_cyclic();
  partial.erase("shear");
  issues = issues_of(partial);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].path, "shear.csr");
  EXPECT_EQ(issues[0].message, "is required, in (0, 1)");
  partial = minimal_cyclic();
  partial["psd"] = {{"kind", "table"}, {"d_mm", {1.0, 0.9}}, {"passing", {0.0, 0.9}}};
  issues = issues_of(partial);
  ASSERT_EQ(issues.size(), 2u);  // a decreasing size; passing ends below 1
  EXPECT_EQ(issues[0].path, "psd.d_mm[1]");
  EXPECT_EQ(issues[1].path, "psd.passing[1]");  // the last entry must be 1
}

TEST(TestSpec, file_paths_resolve_relative_to_the_source_and_must_exist) {
  shearlab::test::TempDir dir;
  std::filesystem::create_directories(dir / "grains");
  std::ofstream(dir / "grains" / "psd.csv") << "d_mm,passing\n1,0\n2,1\n";
  auto partial = minimal_cyclic();
  partial["psd"] = {{"kind", "file"}, {"path", "grains/psd.csv"}};
  const auto spec = resolve_test_spec(partial, (dir / "c.json").string());
  EXPECT_EQ(spec["psd"]["path"],
            std::filesystem::weakly_canonical(dir / "grains" / "psd.csv").string());
  EXPECT_EQ(spec["psd"]["file_sha256"], sha256_file_hex(dir / "grains" / "psd.csv"));
  // a resolved spec carries the file's checksum: a changed file is caught, and changes
  // the job's identity
  EXPECT_EQ(resolve_test_spec(spec, (dir / "c.json").string()), spec);
  std::ofstream(dir / "grains" / "psd.csv") << "d_mm,passing\n1,0\n3,1\n";
  EXPECT_THROW(resolve_test_spec(spec, (dir / "c.json").string()), shearlab::InputError);
  EXPECT_NE(spec_hash(resolve_test_spec(partial, (dir / "c.json").string())), spec_hash(spec));
  partial["psd"]["path"] = "grains/missing.csv";
  EXPECT_THROW(resolve_test_spec(partial, (dir / "c.json").string()), shearlab::InputError);
}

TEST(TestSpec, file_outside_the_allowed_folders_is_an_error) {
  shearlab::test::TempDir dir;
  std::filesystem::create_directories(dir / "campaign");
  std::ofstream(dir / "secret.csv") << "d_mm,passing\n1,0\n2,1\n";
  auto partial = minimal_cyclic();
  partial["psd"] = {{"kind", "file"}, {"path", "../secret.csv"}};
  ResolveOptions options;
  options.base_dir = dir / "campaign";
  options.allowed_roots = {dir / "campaign"};
  std::vector<SpecIssue> issues;
  resolve_test_spec(partial, options, issues);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].path, "psd.path");
  EXPECT_NE(issues[0].message.find("outside the allowed folders"), std::string::npos)
      << issues[0].message;
}

TEST(TestSpec, hash_ignores_key_order_and_integer_spelling_but_not_values_or_version) {
  auto a = minimal_cyclic();
  auto b = json::parse(R"({"shear": {"csr": 0.12}, "consolidation": {"sigma_z0_kPa": 200.0},
                           "specimen": {"e0": 0.74}, "protocol": "undrained_cyclic",
                           "test_id": "DEM-CSS-U-200-012"})");
  const auto ra = resolve_test_spec(a, "a.json");
  const auto rb = resolve_test_spec(b, "b.json");
  EXPECT_EQ(spec_hash(ra), spec_hash(rb));
  EXPECT_EQ(spec_hash(ra).size(), 64u);
  b["shear"]["csr"] = 0.14;
  EXPECT_NE(spec_hash(ra), spec_hash(resolve_test_spec(b, "b.json")));
  EXPECT_NE(spec_hash(ra, "0.1.0"), spec_hash(ra, "0.2.0"));
}

TEST(TestSpec, plate_roughness_is_optional_and_names_its_choices_when_wrong) {
  // Absent stays absent (flat): no default is filled in, so earlier specs keep their hashes.
  const auto plain = resolve_test_spec(minimal_cyclic(), "spec.json");
  EXPECT_FALSE(plain["material"].contains("plate_roughness"));
  auto partial = minimal_cyclic();
  partial["material"]["plate_roughness"] = "glued_grains";
  EXPECT_EQ(resolve_test_spec(partial, "spec.json")["material"]["plate_roughness"], "glued_grains");
  partial["material"]["plate_roughness"] = "bumpy";
  const auto issues = issues_of(partial);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].path, "material.plate_roughness");
  EXPECT_NE(issues[0].message.find("flat"), std::string::npos) << issues[0].message;
  EXPECT_NE(issues[0].message.find("glued_grains"), std::string::npos) << issues[0].message;
}

// Integers are compared as integers: through a double, 2^53 + 1 became 2^53 and 2^63 or more
// became INT64_MIN (a cast out of range); every integer field has an upper bound.
TEST(TestSpec, integers_are_kept_exactly_or_refused_naming_path_and_range) {
  auto partial = minimal_cyclic();
  partial["seed"] = 9007199254740991ll;  // 2^53 - 1, the largest seed
  std::vector<SpecIssue> issues;
  const json resolved = resolve_test_spec(partial, ResolveOptions{}, issues);
  ASSERT_TRUE(issues.empty()) << issues[0].message;
  EXPECT_EQ(resolved["seed"].get<std::int64_t>(), 9007199254740991ll);
  for (const json& seed : {json(9007199254740993ll), json(9223372036854775807ll), json(18446744073709551615ull),
                           json(1e20), json(-1)}) {
    partial["seed"] = seed;
    const auto found = issues_of(partial);
    ASSERT_EQ(found.size(), 1u) << seed.dump();
    EXPECT_EQ(found[0].path, "seed");
    EXPECT_EQ(found[0].message, seed.dump() + " is outside [0, 9007199254740991]");
  }
  const struct {
    const char* pointer;
    json value;
    const char* path;
    const char* range;
  } too_large[] = {
      {"/numerics/output_points", 2147483648ll, "numerics.output_points", "[10, 1e+06]"},
      {"/shear/n_cycles_max", 3000000000ll, "shear.n_cycles_max", "[1, 100000]"},
      {"/numerics/snapshot_cycles", json::array({0, 3000000000ll}), "numerics.snapshot_cycles[1]", "[0, 100000]"},
  };
  for (const auto& c : too_large) {
    auto p = minimal_cyclic();
    p[json::json_pointer(c.pointer)] = c.value;
    const auto found = issues_of(p);
    ASSERT_EQ(found.size(), 1u) << c.path;
    EXPECT_EQ(found[0].path, c.path);
    EXPECT_NE(found[0].message.find(std::string("is outside ") + c.range), std::string::npos) << found[0].message;
  }
}
