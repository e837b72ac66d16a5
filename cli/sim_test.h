#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/io/test_record.h"
#include "engine/protocols/test_definition.h"

namespace shearlab::cli {

// The edge between the JSON test spec (docs/test-spec.md) and the engine: resolves and
// validates the spec (runner::resolve_test_spec), converts it to SI and typed structs,
// runs the test and writes summary.json next to test.h5 in out_dir.
struct SimTestOptions {
  int threads = 0;
  bool quiet = false;
};

engine::TestDefinition test_definition_from_json(const nlohmann::json& resolved, const std::string& source);
nlohmann::json summary_to_json(const engine::TestSummary& s);

// Returns the summary it wrote. Throws InputError for a bad spec, RuntimeError on failure.
engine::TestSummary run_test_spec(const nlohmann::json& spec, const std::string& source,
                                  const std::filesystem::path& out_dir, const SimTestOptions& options);

}  // namespace shearlab::cli
