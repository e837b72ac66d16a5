#pragma once
// Campaign -> jobs in the database.
#include <filesystem>

#include "db/database.h"
#include "db/queue.h"
#include "runner/campaign.h"

namespace shearlab::runner {

// Opens (creating and migrating) the results database and makes sure the results table
// has its generated columns (runner/result_columns.h).
db::Database open_results_database(const std::filesystem::path& file);

// Submits every job of an expanded campaign; idempotent (jobs are keyed by spec hash).
db::SubmitReport submit_campaign(db::Database& database, const Campaign& campaign);

}  // namespace shearlab::runner
