#include "runner/verify.h"

#include <filesystem>

#include "runner/sha256.h"

namespace shearlab::runner {

std::vector<ArtifactProblem> verify_artifacts(db::Database& database,
                                              const std::optional<std::string>& campaign) {
  db::Statement s(database, R"sql(
    SELECT j.test_id, a.path, a.size, a.sha256 FROM artifacts a JOIN jobs j ON j.job_hash = a.job_hash
    WHERE j.state = 'done'
      AND (?1 IS NULL OR j.job_hash IN (SELECT job_hash FROM campaign_jobs WHERE campaign = ?1))
    ORDER BY j.rowid, a.name)sql");
  s.bind(1, campaign);
  std::vector<ArtifactProblem> out;
  while (s.step()) {
    const std::string path = s.column_text(1);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      out.push_back({s.column_text(0), path, "missing"});
      continue;
    }
    const auto size = static_cast<std::int64_t>(std::filesystem::file_size(path, ec));
    if (size != s.column_int(2)) {
      out.push_back(
          {s.column_text(0), path,
           "size " + std::to_string(size) + " != recorded " + std::to_string(s.column_int(2))});
      continue;
    }
    if (sha256_file_hex(path) != s.column_text(3))
      out.push_back({s.column_text(0), path, "sha256 differs from the recorded one"});
  }
  return out;
}

}  // namespace shearlab::runner
