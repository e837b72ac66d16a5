// campaign validate|submit|list. Full schema validation and submission arrive with
// the campaigns/queue issue (#5); until then validate checks that the file is
// readable JSON and says what it cannot check yet.
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "core/errors.h"

namespace shearlab::cli {

void register_campaign(CLI::App& app, Context&) {
  auto* campaign = app.add_subcommand("campaign", "Validate, submit and list campaigns");
  campaign->require_subcommand(1);

  auto* validate = campaign->add_subcommand("validate", "Check a campaign file");
  static std::string file;
  validate->add_option("FILE", file, "campaign JSON file")->required();
  validate->callback([] {
    std::ifstream in(file);
    if (!in) throw InputError(file, "", "cannot open the campaign file");
    try {
      const auto doc = nlohmann::json::parse(in);
      if (!doc.is_object()) throw InputError(file, "", "a campaign must be a JSON object");
    } catch (const nlohmann::json::parse_error& e) {
      throw InputError(file, "", std::string("not valid JSON: ") + e.what());
    }
    not_landed("campaign validate", "schema checks arrive with issue #5 (campaigns and queue)");
  });

  auto* submit = campaign->add_subcommand("submit", "Expand a campaign into queued jobs");
  submit->allow_extras();
  submit->callback([] { not_landed("campaign submit", "it arrives with issue #5"); });
  auto* list = campaign->add_subcommand("list", "List submitted campaigns");
  list->callback([] { not_landed("campaign list", "it arrives with issue #5"); });
}

}  // namespace shearlab::cli
