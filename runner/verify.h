#pragma once
// Checks that every recorded artifact is still there with its size and SHA-256.
#include <optional>
#include <string>
#include <vector>

#include "db/database.h"

namespace shearlab::runner {

struct ArtifactProblem {
  std::string test_id;
  std::string path;
  std::string problem;  // "missing", "size 10 != recorded 12", "sha256 differs"
};

// Every artifact of every done job (of `campaign`, or all).
std::vector<ArtifactProblem> verify_artifacts(db::Database& database,
                                              const std::optional<std::string>& campaign);

}  // namespace shearlab::runner
