#pragma once
// The published JSON Schema of a campaign file (docs/campaign.schema.json), generated
// from the schema table so that it cannot drift from what the parser accepts.
#include <nlohmann/json.hpp>

namespace shearlab::runner {

// JSON Schema (draft 2020-12) of one partial test spec.
nlohmann::json test_spec_json_schema();

// JSON Schema of a campaign file.
nlohmann::json campaign_json_schema();

}  // namespace shearlab::runner
