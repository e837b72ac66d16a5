#include "runner/submit.h"

#include "runner/result_columns.h"

namespace shearlab::runner {

db::Database open_results_database(const std::filesystem::path& file) {
  db::Database database(file);
  db::ensure_result_columns(database, result_columns());
  return database;
}

db::SubmitReport submit_campaign(db::Database& database, const Campaign& campaign) {
  std::vector<db::NewJob> jobs;
  jobs.reserve(campaign.jobs.size());
  for (const auto& j : campaign.jobs) {
    db::NewJob n;
    n.job_hash = j.job_hash;
    n.test_id = j.test_id;
    n.protocol = j.protocol;
    n.spec_json = canonical_json(j.spec);
    if (j.reference) n.reference_json = j.reference->dump();
    n.engine_version = engine_version();
    n.max_attempts = campaign.max_attempts;
    jobs.push_back(std::move(n));
  }
  db::CampaignRecord record{campaign.name, campaign.description, campaign.source.string(),
                            campaign.document.dump(), campaign.campaign_hash};
  return db::submit_campaign(database, record, jobs, db::unix_now());
}

}  // namespace shearlab::runner
