#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

using nlohmann::json;

namespace {
const std::string kSpecs = std::string(SHEARLAB_SOURCE_DIR) + "/tests/engine/apparatus/specs/";
const char* kDemo[] = {"DEMO-SS-D-100", "DEMO-SS-D-200", "DEMO-SS-U-200", "DEMO-PSS-U-200", "DEMO-CSS-U-200-012"};
}  // namespace

// The demo set end to end (about 75 s of CPU): what docs/reproduction-apparatus.md reports.
TEST(DemoRun, demo_set_runs_and_shows_the_documented_behaviour) {
  shearlab::test::TempDir dir;
  std::map<std::string, json> s;
  for (const char* name : kDemo) {
    const auto out = dir / name;
    const auto r = shearlab::test::run_shearlab("sim '" + kSpecs + name + ".json' --quiet --out '" + out.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << name << "\n" << r.output;
    std::ifstream in(out / "summary.json");
    s[name] = json::parse(in);
    // Cyclic: the strain runs away shortly before the criteria are met, and I with it.
    if (s[name]["protocol"] != "undrained_cyclic") {
      EXPECT_FALSE(s[name]["inertial_limit_exceeded"].get<bool>()) << name;
    }
  }
  for (const char* d : {"DEMO-SS-D-100", "DEMO-SS-D-200"}) {
    EXPECT_LT(s[d]["peak"]["gamma"].get<double>(), 0.1) << d;  // 0.04 and 0.09 measured
    EXPECT_GT(s[d]["final"]["e"].get<double>(), s[d]["e0"].get<double>() + 0.1) << d;  // dense: dilates
  }
  EXPECT_LT(s["DEMO-SS-U-200"]["final"]["r_u"].get<double>(), 0.0);  // dilative at e0 0.75
  EXPECT_FALSE(s["DEMO-CSS-U-200-012"]["n_liq"]["gamma_da_7.5"].is_null());
  EXPECT_LT(s["DEMO-CSS-U-200-012"]["n_liq"]["gamma_da_7.5"].get<double>(), 10.0);
}
