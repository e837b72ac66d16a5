// Campaign files: the paper's campaigns, expansion, errors with JSON paths, the schema.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/errors.h"
#include "runner/campaign.h"
#include "runner/json_schema.h"
#include "runner/sha256.h"
#include "runner/spec_schema.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

using nlohmann::json;
using namespace shearlab::runner;
namespace fs = std::filesystem;

namespace {

const fs::path kCampaigns = fs::path(SHEARLAB_SOURCE_DIR) / "campaigns";

std::vector<SpecIssue> issues_of(const json& doc, const fs::path& source = "/tmp/c.json") {
  std::vector<SpecIssue> issues;
  expand_campaign(doc, source, {}, issues);
  return issues;
}

json base_campaign() {
  return json::parse(
      R"({"name": "t", "defaults": {"specimen": {"e0": 0.7}, "consolidation": {"sigma_z0_kPa": 100}},
                         "tests": [{"test_id": "a", "protocol": "drained_monotonic"}]})");
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(Campaign, paper_table3_has_the_ten_dem_tests_with_the_papers_ids_and_values) {
  const auto c = load_campaign(kCampaigns / "paper-table3.json");
  ASSERT_EQ(c.jobs.size(), 10u);
  const char* ids[] = {"DEM-SS-D-100",      "DEM-SS-D-200",     "DEM-SS-U-100",
                       "DEM-SS-U-200",      "DEM-CSS-U-100-01", "DEM-CSS-U-100-012",
                       "DEM-CSS-U-100-014", "DEM-CSS-U-200-01", "DEM-CSS-U-200-012",
                       "DEM-CSS-U-200-014"};
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(c.jobs[i].test_id, ids[i]);
  const auto& last = c.jobs[9].spec;
  EXPECT_EQ(last["protocol"], "undrained_cyclic");
  EXPECT_DOUBLE_EQ(last["specimen"]["e0"].get<double>(), 0.74);
  EXPECT_DOUBLE_EQ(last["consolidation"]["sigma_z0_kPa"].get<double>(), 200);
  EXPECT_DOUBLE_EQ(last["shear"]["csr"].get<double>(), 0.14);
  EXPECT_DOUBLE_EQ((*c.jobs[0].reference)["psi0"].get<double>(), -0.05);
}

TEST(Campaign, paper_table1_twins_match_the_lab_state_parameter_on_the_dem_csl) {
  const auto c = load_campaign(kCampaigns / "paper-table1.json");
  ASSERT_EQ(c.jobs.size(), 7u);
  // Twin of Exp-SS-D-100: psi0 -0.04 at 100 kPa; e_cs = 0.805 - 0.0108 * 1^0.7 = 0.7942
  EXPECT_NEAR(c.jobs[0].spec["specimen"]["e0"].get<double>(), 0.7542, 1e-9);
  EXPECT_EQ((*c.jobs[0].reference)["test_id"], "Exp-SS-D-100");
  // 200 kPa: e_cs = 0.805 - 0.0108 * 2^0.7 = 0.787456..., psi0 -0.05
  EXPECT_NEAR(c.jobs[6].spec["specimen"]["e0"].get<double>(),
              0.805 - 0.0108 * std::pow(2.0, 0.7) - 0.05, 1e-6);
}

TEST(Campaign, demo_is_small_and_covers_every_protocol_it_needs) {
  const auto c = load_campaign(kCampaigns / "demo.json");
  std::map<std::string, int> protocols;
  for (const auto& j : c.jobs) {
    ++protocols[j.protocol];
    // a few hundred particles: a specimen a few grain sizes across
    EXPECT_LE(j.spec["specimen"]["length_mm"].get<double>(), 25.0) << j.test_id;
    EXPECT_LE(j.spec["specimen"]["height_mm"].get<double>(), 10.0) << j.test_id;
  }
  EXPECT_EQ(protocols["drained_monotonic"], 3);  // 100 and 200 kPa, and 200 with glued-grain plates
  EXPECT_EQ(protocols["undrained_monotonic"], 1);
  EXPECT_EQ(protocols["periodic_simple_shear"], 1);
  EXPECT_EQ(protocols["periodic_drained_simple_shear"], 1);
  EXPECT_GE(protocols["undrained_cyclic"], 2);  // two CSRs: a CSR-N curve
  int glued = 0;
  for (const auto& j : c.jobs)
    if (j.spec["material"].value("plate_roughness", "flat") == "glued_grains") ++glued;
  EXPECT_EQ(glued, 1);
}

TEST(Campaign, matrix_expands_the_cartesian_product_with_generated_ids) {
  auto doc = base_campaign();
  doc.erase("tests");
  doc["matrix"] = json::parse(R"([{"id": "CSS-{consolidation.sigma_z0_kPa}-{shear.csr}",
      "test": {"protocol": "undrained_cyclic"},
      "axes": {"consolidation.sigma_z0_kPa": [100, 200], "shear.csr": [0.1, 0.12, 0.14]}}])");
  std::vector<SpecIssue> issues;
  const auto c = expand_campaign(doc, "/tmp/c.json", {}, issues);
  ASSERT_TRUE(issues.empty()) << issues[0].path << ": " << issues[0].message;
  ASSERT_EQ(c.jobs.size(), 6u);
  EXPECT_EQ(c.jobs[0].test_id, "CSS-100-01");
  EXPECT_EQ(c.jobs[1].test_id, "CSS-100-012");
  EXPECT_EQ(c.jobs[5].test_id, "CSS-200-014");
  EXPECT_DOUBLE_EQ(c.jobs[5].spec["shear"]["csr"].get<double>(), 0.14);
}

TEST(Campaign, seeds_repeat_every_test_with_distinct_ids_and_hashes) {
  auto doc = base_campaign();
  doc["seeds"] = {1, 2, 3};
  std::vector<SpecIssue> issues;
  const auto c = expand_campaign(doc, "/tmp/c.json", {}, issues);
  ASSERT_EQ(c.jobs.size(), 3u);
  EXPECT_EQ(c.jobs[2].test_id, "a-s3");
  EXPECT_EQ(c.jobs[2].spec["seed"], 3);
  EXPECT_NE(c.jobs[0].job_hash, c.jobs[1].job_hash);
}

TEST(Campaign, errors_point_at_the_defaults_when_the_value_came_from_there) {
  auto doc = base_campaign();
  doc["defaults"]["material"] = {{"kratio", 0}};
  doc["tests"].push_back({{"test_id", "b"}, {"protocol", "drained_monotonic"}});
  const auto issues = issues_of(doc);
  ASSERT_EQ(issues.size(), 1u);  // reported once, not once per test
  EXPECT_EQ(issues[0].path, "defaults.material.kratio");
  EXPECT_EQ(issues[0].message, "0 is outside (0, 100]");
}

TEST(Campaign, duplicate_ids_unknown_keys_and_missing_name_are_errors) {
  auto doc = base_campaign();
  doc.erase("name");
  doc["tests"].push_back({{"test_id", "a"}, {"protocol", "drained_monotonic"}, {"colour", "red"}});
  doc["tests"].push_back({{"test_id", "a"}, {"protocol", "undrained_monotonic"}});
  doc["matrx"] = json::array();
  std::set<std::string> paths;
  for (const auto& i : issues_of(doc)) paths.insert(i.path);
  EXPECT_EQ(paths, (std::set<std::string>{"name", "matrx", "tests[1].colour", "tests[2].test_id"}));
}

TEST(Campaign, psi0_needs_a_csl_and_excludes_e0) {
  auto doc = base_campaign();
  doc["tests"][0]["psi0"] = -0.05;
  auto issues = issues_of(doc);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].path, "tests[0].psi0");
  doc["csl"] = {{"Gamma", 0.805}, {"gamma", -0.0108}};
  doc["tests"][0]["specimen"] = {{"e0", 0.7}};
  issues = issues_of(doc);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_NE(issues[0].message.find("not both"), std::string::npos);
}

TEST(Campaign, malformed_json_is_an_input_error_naming_the_file) {
  shearlab::test::TempDir dir;
  std::ofstream(dir / "c.json") << "{ \"name\": ";
  try {
    load_campaign(dir / "c.json");
    FAIL();
  } catch (const shearlab::InputError& e) {
    EXPECT_EQ(e.source(), (dir / "c.json").string());
  }
}

TEST(CampaignSchema, published_file_equals_the_generated_schema) {
  const auto published =
      json::parse(slurp(fs::path(SHEARLAB_SOURCE_DIR) / "docs" / "campaign.schema.json"));
  EXPECT_EQ(published, campaign_json_schema())
      << "regenerate with: shearlab campaign schema > docs/campaign.schema.json";
}

TEST(CampaignSchema, lists_every_field_the_parser_accepts_and_nothing_else) {
  const auto schema = campaign_json_schema();
  const auto& entry = schema["$defs"]["entry"]["properties"];
  std::size_t leaves = 0;
  for (const auto& f : test_spec_fields()) {
    const auto dot = f.path.find('.');
    const auto& node = dot == std::string::npos
                           ? entry[f.path]
                           : entry[f.path.substr(0, dot)]["properties"][f.path.substr(dot + 1)];
    ASSERT_FALSE(node.is_null()) << f.path;
    if (f.type == FieldType::choice) {
      EXPECT_EQ(node["enum"], json(f.choices)) << f.path;
    }
    if (f.type == FieldType::number && f.range.lo) {
      EXPECT_EQ(node[f.range.lo->inclusive ? "minimum" : "exclusiveMinimum"], f.range.lo->value)
          << f.path;
    }
    ++leaves;
  }
  std::size_t schema_leaves = 0;
  for (const auto& [key, node] : entry.items()) {
    if (key == "psi0" || key == "reference") continue;
    schema_leaves += node.contains("properties") ? node["properties"].size() : 1;
  }
  EXPECT_EQ(schema_leaves, leaves);
  std::set<std::string> top;
  for (const auto& [key, node] : schema["properties"].items()) {
    (void)node;
    top.insert(key);
  }
  EXPECT_EQ(top, std::set<std::string>(campaign_keys().begin(), campaign_keys().end()));
}

TEST(CampaignCli, bad_campaigns_exit_2_with_the_json_path_and_leave_the_database_unchanged) {
  shearlab::test::TempDir dir;
  const auto db = (dir / "q.db").string();
  auto r = shearlab::test::run_shearlab("--db '" + db + "' campaign submit '" +
                                        (kCampaigns / "demo.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto before = sha256_file_hex(db);
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {"{ \"name\": ", "not valid JSON"},
      {R"({"name": "demo", "tests": [{"test_id": "x", "protocol": "drained_monotonic", "specimen": {"e0": 0.7},
           "consolidation": {"sigma_z0_kPa": 100}, "shear": {"gamma_maxx": 1}}]})",
       "tests[0].shear.gamma_maxx: unknown field"},
      {R"({"name": "demo", "tests": [{"test_id": "x", "protocol": "drained_monotonic", "specimen": {"e0": "dense"},
           "consolidation": {"sigma_z0_kPa": 100}}]})",
       "tests[0].specimen.e0: expected a number"},
      {R"({"name": "demo", "tests": [{"test_id": "x", "protocol": "undrained_cyclic", "specimen": {"e0": 0.7},
           "consolidation": {"sigma_z0_kPa": 100}, "shear": {"csr": 1.4}}]})",
       "tests[0].shear.csr: 1.4 is outside (0, 1)"},
      {R"({"name": "demo", "tests": [{"test_id": "x", "protocol": "drained_monotonic", "specimen": {"e0": 0.7},
           "consolidation": {"sigma_z0_kPa": 100}, "psd": {"kind": "file", "path": "nope.csv"}}]})",
       "tests[0].psd.path: \"nope.csv\": no such file"},
      {R"({"name": "demo", "tests": [{"test_id": "x", "protocol": "drained_monotonic", "specimen": {"e0": 0.7},
           "consolidation": {"sigma_z0_kPa": 100}, "sphericity": {"kind": "file", "path": "../outside.csv"}}]})",
       "tests[0].sphericity.path: \"../outside.csv\" resolves to"},
  };
  fs::create_directories(dir / "c");
  std::ofstream(dir / "outside.csv") << "s,cdf\n0.8,0\n1,1\n";
  for (const auto& c : cases) {
    std::ofstream(dir / "c" / "bad.json") << c.text;
    for (const char* verb : {"validate", "submit"}) {
      r = shearlab::test::run_shearlab("--db '" + db + "' campaign " + verb + " '" +
                                       (dir / "c" / "bad.json").string() + "'");
      EXPECT_EQ(r.exit_code, 2) << verb << ": " << r.output;
      EXPECT_NE(r.output.find(c.expect), std::string::npos) << verb << ": " << r.output;
    }
  }
  EXPECT_EQ(sha256_file_hex(db), before);
}

TEST(CampaignCli, resubmission_is_idempotent_and_a_changed_parameter_adds_only_that_job) {
  shearlab::test::TempDir dir;
  const auto db = "--db '" + (dir / "q.db").string() + "' ";
  auto doc = json::parse(slurp(kCampaigns / "demo.json"));
  // the campaign's data files travel with it (paths resolve relative to the campaign)
  fs::copy(kCampaigns / "data", dir / "data", fs::copy_options::recursive);
  std::ofstream(dir / "demo.json") << doc.dump();
  const auto n = std::to_string(load_campaign(dir / "demo.json").jobs.size());
  const auto n_minus_1 = std::to_string(load_campaign(dir / "demo.json").jobs.size() - 1);
  auto r =
      shearlab::test::run_shearlab(db + "campaign submit '" + (dir / "demo.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(n + " new jobs"), std::string::npos) << r.output;
  r = shearlab::test::run_shearlab(db + "campaign submit '" + (dir / "demo.json").string() + "'");
  EXPECT_NE(r.output.find("0 new jobs, " + n + " already known"), std::string::npos) << r.output;
  doc["tests"][0]["consolidation"]["sigma_z0_kPa"] = 150;
  std::ofstream(dir / "demo.json") << doc.dump();
  r = shearlab::test::run_shearlab(db + "campaign submit '" + (dir / "demo.json").string() + "'");
  EXPECT_NE(r.output.find("1 new jobs, " + n_minus_1 + " already known, 1 superseded"),
            std::string::npos)
      << r.output;
}

TEST(CampaignSchema, field_table_in_the_docs_equals_the_schema_table) {
  const auto doc = slurp(fs::path(SHEARLAB_SOURCE_DIR) / "docs" / "campaign.md");
  const std::string begin = "<!-- spec-fields:begin -->\n", end = "<!-- spec-fields:end -->";
  const auto b = doc.find(begin), e = doc.find(end);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  EXPECT_EQ(doc.substr(b + begin.size(), e - b - begin.size()), spec_fields_markdown())
      << "regenerate the block with: shearlab campaign schema --markdown";
}

// The published schema and the parser agree on every bound: a value just inside each
// bound the schema states is accepted by the parser, a value just outside is rejected.
TEST(CampaignSchema, every_numeric_bound_in_the_schema_is_the_parsers_bound) {
  const auto entry = campaign_json_schema()["$defs"]["entry"]["properties"];
  auto base =
      json::parse(R"({"test_id": "x", "protocol": "undrained_cyclic", "specimen": {"e0": 0.7},
                              "consolidation": {"sigma_z0_kPa": 100}, "shear": {"csr": 0.1}})");
  int checked = 0;
  for (const auto& f : test_spec_fields()) {
    if (f.when && f.path != "shear.csr") continue;  // needs another kind; covered elsewhere
    const auto dot = f.path.find('.');
    json node = dot == std::string::npos
                    ? entry[f.path]
                    : entry[f.path.substr(0, dot)]["properties"][f.path.substr(dot + 1)];
    if (node.contains("oneOf")) node = node["oneOf"][0];
    if (node.contains("items")) continue;  // arrays: element bounds tested in TestSpec
    const bool integer = node.value("type", "") == "integer";
    const double step = integer ? 1.0 : 1e-9;
    std::vector<std::pair<double, bool>> probes;  // value, expected accepted
    for (const auto& [key, ok_offset, bad_offset] :
         {std::tuple{"minimum", 0.0, -step}, std::tuple{"exclusiveMinimum", step, 0.0},
          std::tuple{"maximum", 0.0, step}, std::tuple{"exclusiveMaximum", -step, 0.0}}) {
      if (!node.contains(key)) continue;
      const double bound = node[key].get<double>();
      const double scale = std::max(1.0, std::abs(bound));
      const double ok = bound + ok_offset * (integer ? 1.0 : scale);
      const double bad = bound + bad_offset * (integer ? 1.0 : scale);
      probes.emplace_back(ok, true);
      probes.emplace_back(bad, false);
    }
    for (const auto& [value, accepted] : probes) {
      auto partial = base;
      partial[json::json_pointer("/" + (dot == std::string::npos ? f.path
                                                                 : f.path.substr(0, dot) + "/" +
                                                                       f.path.substr(dot + 1)))] =
          integer ? json(static_cast<std::int64_t>(value)) : json(value);
      std::vector<SpecIssue> issues;
      resolve_test_spec(partial, ResolveOptions{}, issues);
      EXPECT_EQ(issues.empty(), accepted) << f.path << " = " << value;
      ++checked;
    }
  }
  EXPECT_GT(checked, 40);
}

TEST(Campaign, seeds_together_with_a_seed_is_an_error_naming_both) {
  auto doc = base_campaign();
  doc["seeds"] = {1, 2};
  doc["tests"][0]["seed"] = 7;
  auto issues = issues_of(doc);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].path, "tests[0].seed");
  EXPECT_NE(issues[0].message.find("seeds"), std::string::npos) << issues[0].message;

  doc = base_campaign();
  doc["seeds"] = {1, 2};
  doc["defaults"]["seed"] = 7;
  issues = issues_of(doc);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].path, "defaults.seed");

  doc = base_campaign();
  doc["seeds"] = {1, 2};
  doc["tests"] = json::array();
  doc["matrix"] = json::parse(
      R"([{"id": "m-{seed}", "test": {"protocol": "drained_monotonic"}, "axes": {"seed": [3, 4]}}])");
  issues = issues_of(doc);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].path, "matrix[0].axes.seed");
}
