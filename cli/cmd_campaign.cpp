// campaign validate|submit|list|schema (docs/campaign.md).
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "core/errors.h"
#include "db/queue.h"
#include "runner/campaign.h"
#include "runner/json_schema.h"
#include "runner/submit.h"

namespace shearlab::cli {
namespace {

struct CampaignArgs {
  std::string file;
  std::vector<std::string> allowed;
  bool dry_run = false;
};

runner::CampaignOptions options_of(const CampaignArgs& a) {
  runner::CampaignOptions o;
  for (const auto& f : a.allowed) o.allowed_folders.emplace_back(f);
  return o;
}

}  // namespace

void register_campaign(CLI::App& app, Context& ctx) {
  auto* campaign = app.add_subcommand("campaign", "Validate, submit and list campaigns");
  campaign->require_subcommand(1);
  auto args = std::make_shared<CampaignArgs>();

  auto* validate =
      campaign->add_subcommand("validate", "Check a campaign file; every error with its JSON path");
  validate->add_option("FILE", args->file, "campaign JSON file")->required();
  validate->add_option("--allow", args->allowed, "extra folder that file paths may point into");
  validate->callback([args] {
    const auto c = runner::load_campaign(args->file, options_of(*args));
    std::cout << args->file << ": campaign " << c.name << " is valid: " << c.jobs.size()
              << " tests\n";
    for (const auto& j : c.jobs)
      std::cout << "  " << j.test_id << "  " << j.protocol << "  " << j.job_hash.substr(0, 12)
                << '\n';
  });

  auto* submit =
      campaign->add_subcommand("submit", "Expand a campaign into queued jobs (idempotent)");
  submit->add_option("FILE", args->file, "campaign JSON file")->required();
  submit->add_option("--allow", args->allowed, "extra folder that file paths may point into");
  submit->callback([args, &ctx] {
    // Validate everything before touching the database: a bad campaign changes nothing.
    const auto c = runner::load_campaign(args->file, options_of(*args));
    auto database = runner::open_results_database(ctx.db_path);
    const auto r = runner::submit_campaign(database, c);
    std::cout << "campaign " << c.name << ": " << c.jobs.size() << " tests, " << r.added
              << " new jobs, " << r.existing << " already known"
              << (r.superseded ? ", " + std::to_string(r.superseded) + " superseded" : "") << " ("
              << ctx.db_path << ")\n";
  });

  auto* list = campaign->add_subcommand("list", "List submitted campaigns and their job counts");
  list->callback([&ctx] {
    if (!std::filesystem::exists(ctx.db_path))
      throw InputError(ctx.db_path, "", "no such database");
    db::Database database(ctx.db_path, db::Database::Mode::read_only);
    std::cout << "campaign                 pending running    done  failed  superseded\n";
    for (const auto& c : db::state_counts(database)) {
      char line[160];
      std::snprintf(line, sizeof line, "%-24s %7d %7d %7d %7d %11d\n", c.campaign.c_str(),
                    c.pending, c.running, c.done, c.failed, c.superseded);
      std::cout << line;
    }
  });

  auto* schema = campaign->add_subcommand(
      "schema", "Print the campaign JSON Schema (docs/campaign.schema.json)");
  static bool markdown = false;
  schema->add_flag("--markdown", markdown, "the test-spec field table (docs/campaign.md) instead");
  schema->callback([] {
    if (markdown) {
      std::cout << runner::spec_fields_markdown();
    } else {
      std::cout << runner::campaign_json_schema().dump(2) << '\n';
    }
  });
}

}  // namespace shearlab::cli
