#include <filesystem>
#include <iostream>
#include <memory>

#include "analysis/report.h"
#include "cli/commands.h"
#include "core/errors.h"

namespace shearlab::cli {

namespace {

// The campaign's results from the database. This is the only place `report` will touch
// the database; when db/ lands the body becomes:
//
//   auto db = db::open(db_path);
//   std::vector<analysis::TestRecord> records;
//   for (const auto& row : db::campaign_results(db, campaign))
//     records.push_back(analysis::make_test_record(row.test_id, row.protocol, row.spec_json,
//                                                  row.summary_json, row.artifact_paths));
//   return records;
std::vector<analysis::TestRecord> campaign_records(const std::string& db_path,
                                                   const std::string& campaign) {
  (void)db_path;
  throw NotAvailable(
      "report --campaign " + campaign +
      " needs the results database, which has not landed yet; use --from-dirs DIR... instead");
}

// Records the fits in the database's `fits` table; with db/ it becomes one
// db::record_fit(db, campaign, row.kind, row.source, row.sigma_z0_kPa, row.params.dump()) per row.
void store_fits(const std::string& db_path, const std::string& campaign,
                const std::vector<analysis::FitRow>& fits) {
  (void)db_path, (void)campaign, (void)fits;
}

struct ReportArgs {
  std::string campaign;
  std::vector<std::string> dirs;
  std::string out = "report";
  std::string criterion;
  std::string micro_test;
  bool quiet = false;
};

}  // namespace

void register_report(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("report", "Write the automated HTML report of a campaign");
  auto args = std::make_shared<ReportArgs>();
  auto* campaign =
      cmd->add_option("--campaign", args->campaign, "Campaign name in the results database");
  auto* dirs = cmd->add_option("--from-dirs", args->dirs,
                               "Job output folders (summary.json + test.h5) instead of a campaign")
                   ->check(CLI::ExistingDirectory);
  campaign->excludes(dirs);
  cmd->add_option("--out", args->out, "Folder for report.html, figures/ and report.json")
      ->capture_default_str();
  cmd->add_option(
      "--criterion", args->criterion,
      "Liquefaction criterion for CSR-N: gamma_da_7.5 | gamma_sa_3.75 | ru_0.95 | failure_line "
      "(default: the tests' stop.liquefaction, else gamma_da_7.5)");
  cmd->add_option("--micro-test", args->micro_test,
                  "Test id for Figs. 10-12 (default: DEM-SS-U-200 or the nearest)");
  cmd->add_flag("--quiet", args->quiet, "No progress lines");
  cmd->callback([args, &ctx] {
    if (args->campaign.empty() && args->dirs.empty())
      throw InputError("command line", "--campaign/--from-dirs",
                       "give a campaign name or job folders");
    analysis::ReportOptions o;
    o.out_dir = args->out;
    o.micro_test = args->micro_test;
    if (!args->criterion.empty())
      o.criterion = analysis::parse_criterion(args->criterion, "command line", "--criterion");
    if (!args->quiet)
      o.progress = [](const std::string& line) { std::cerr << "report: " << line << '\n'; };
    std::vector<analysis::TestRecord> records;
    if (!args->campaign.empty()) {
      o.campaign = args->campaign;
      records = campaign_records(ctx.db_path, args->campaign);
    } else {
      std::vector<std::filesystem::path> paths(args->dirs.begin(), args->dirs.end());
      records = analysis::load_job_dirs(paths, o.progress);
    }
    const auto result = analysis::write_report(records, o);
    if (!args->campaign.empty()) store_fits(ctx.db_path, args->campaign, result.fits);
    std::cout << result.html.string() << ": " << result.figures.size() << " figures, "
              << result.absent.size() << " not drawn\n";
    for (const auto& a : result.absent)
      std::cout << "  not drawn: " << a.id << ": " << a.reason << '\n';
  });
}

}  // namespace shearlab::cli
