#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "runner/test_spec.h"

using nlohmann::json;

namespace {
const std::string kSpecs = std::string(SHEARLAB_SOURCE_DIR) + "/tests/engine/apparatus/specs/";
json load(const std::string& name) {
  std::ifstream in(kSpecs + name + ".json");
  return json::parse(in);
}
const char* kDemo[] = {"DEMO-SS-D-100", "DEMO-SS-D-200", "DEMO-SS-U-200", "DEMO-PSS-U-200", "DEMO-CSS-U-200-012"};
}  // namespace

TEST(DemoSpecs, every_spec_resolves_without_issues) {
  for (const char* name : kDemo) EXPECT_NO_THROW(shearlab::runner::resolve_test_spec(load(name), kSpecs + name));
  for (const char* name : {"DEM-CSS-U-200-012", "DEM-CSS-U-200-012-psi-0.06"})
    EXPECT_NO_THROW(shearlab::runner::resolve_test_spec(load(name), kSpecs + name)) << name;
}

