#pragma once
// Campaigns (docs/campaign.md): a JSON file with defaults, tests, matrix expansions and
// seeds, expanded into fully resolved test specs, one job each.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "runner/test_spec.h"

namespace shearlab::runner {

struct CampaignJob {
  std::string origin;  // where it came from in the file: "tests[3]" or "matrix[0] #2"
  std::string test_id;
  std::string protocol;
  nlohmann::json spec;                      // resolved (docs/test-spec.md)
  std::optional<nlohmann::json> reference;  // the paper's values, not part of the identity
  std::string job_hash;                     // spec_hash(spec)
};

struct Campaign {
  std::string name;
  std::string description;
  std::filesystem::path source;  // absolute path of the campaign file
  nlohmann::json document;       // the file as parsed
  std::string campaign_hash;     // SHA-256 of the canonical document
  int max_attempts = 3;
  std::vector<CampaignJob> jobs;  // in file order: tests, then matrix
};

struct CampaignOptions {
  // Folders, besides the campaign's own folder tree, that "file" paths may point into.
  std::vector<std::filesystem::path> allowed_folders;
};

// Validates the whole document, collecting every problem with its JSON path.
Campaign expand_campaign(const nlohmann::json& document, const std::filesystem::path& source,
                         const CampaignOptions& options, std::vector<SpecIssue>& issues);

// Reads, validates and expands a campaign file; throws InputError (exit 2) listing every
// problem, with the file as source.
Campaign load_campaign(const std::filesystem::path& file, const CampaignOptions& options = {});

// The top-level keys of a campaign and of a campaign test entry beyond the spec fields.
const std::vector<std::string>& campaign_keys();
const std::vector<std::string>& campaign_test_extra_keys();
const std::vector<std::string>& reference_keys();

}  // namespace shearlab::runner
