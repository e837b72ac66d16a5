#pragma once
// The published JSON Schema of a campaign file (docs/campaign.schema.json), generated
// from the schema table so that it cannot drift from what the parser accepts.
#include <nlohmann/json.hpp>
#include <string>

namespace shearlab::runner {

// JSON Schema (draft 2020-12) of one partial test spec.
nlohmann::json test_spec_json_schema();

// JSON Schema of a campaign file.
nlohmann::json campaign_json_schema();

}  // namespace shearlab::runner

namespace shearlab::runner {

// The test-spec fields as a Markdown table (path, type, unit, range, default, doc), for
// docs/campaign.md; a test keeps the doc equal to it.
std::string spec_fields_markdown();

}  // namespace shearlab::runner
