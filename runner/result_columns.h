#pragma once
// The queryable columns of the results table: every scalar of summary.json
// (docs/test-spec.md) and every scalar field of the test-spec schema table.
#include <vector>

#include "db/results.h"

namespace shearlab::runner {

std::vector<db::ResultColumn> result_columns();

}  // namespace shearlab::runner
