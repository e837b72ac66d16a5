#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "analysis/fit_rows.h"
#include "analysis/report.h"
#include "db/database.h"
#include "db/results.h"
#include "cli/commands.h"
#include "cli/out_dir.h"
#include "core/errors.h"

namespace shearlab::cli {

namespace {

// The campaign's results from the database: the only place `report` touches it.
std::vector<analysis::TestRecord> campaign_records(const std::string& db_path,
                                                   const std::string& campaign) {
  if (!std::filesystem::exists(db_path))
    throw InputError(db_path, "--db", "no results database here (submit and run a campaign first)");
  db::Database database(db_path, db::Database::Mode::read_only);
  std::vector<analysis::TestRecord> records;
  for (const auto& row : db::campaign_results(database, campaign)) {
    std::vector<std::filesystem::path> artifacts;
    for (const auto& a : row.artifacts) artifacts.emplace_back(a.path);
    records.push_back(analysis::make_test_record(row.test_id, row.protocol, row.spec_json,
                                                 row.summary_json, artifacts));
  }
  if (records.empty())
    throw InputError(db_path, "--campaign", "campaign '" + campaign + "' has no finished jobs");
  return records;
}

// Records the fits in the database's `fits` table, one row per fit.
void store_fits(const std::string& db_path, const std::string& campaign,
                const std::vector<analysis::FitRow>& fits) {
  db::Database database(db_path);
  const double now = db::unix_now();
  for (const auto& f : fits) {
    nlohmann::json p = f.params;
    p["source"] = f.source;
    if (f.sigma_z0_kPa > 0) p["sigma_z0_kPa"] = f.sigma_z0_kPa;
    db::record_fit(database, campaign, f.kind, p.dump(), now);
  }
}

struct ReportArgs {
  std::string campaign;
  std::vector<std::string> dirs;
  std::string out = "report";
  std::string criterion;
  std::string micro_test;
  std::optional<double> steady_window, steady_e_change, steady_ratio_change;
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
  cmd->add_option("--steady-window", args->steady_window,
                  "Shear strain over which a monotonic test must be steady to be at its critical "
                  "state (default 0.05; e.g. 0.2 for tests sheared to 1.0)");
  cmd->add_option("--steady-e-change", args->steady_e_change,
                  "Largest change of e over that window at a critical state (default 0.002)");
  cmd->add_option("--steady-ratio-change", args->steady_ratio_change,
                  "Largest change of tau/sigma'_z over that window (default 0.02)");
  cmd->add_flag("--quiet", args->quiet, "No progress lines");
  cmd->callback([args, &ctx] {
    if (args->campaign.empty() && args->dirs.empty())
      throw InputError("command line", "--campaign/--from-dirs",
                       "give a campaign name or job folders");
    check_out_dir(args->out);
    analysis::ReportOptions o;
    o.out_dir = args->out;
    o.micro_test = args->micro_test;
    const auto check = [](const std::optional<double>& v, const char* name, double hi) {
      if (v && !(*v > 0 && *v <= hi))
        throw InputError("command line", name,
                         "must be in (0, " + std::to_string(hi) + "], got " + std::to_string(*v));
      return v;
    };
    o.steady_window = check(args->steady_window, "--steady-window", 2.0);
    o.steady_e_change = check(args->steady_e_change, "--steady-e-change", 1.0);
    o.steady_ratio_change = check(args->steady_ratio_change, "--steady-ratio-change", 1.0);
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
