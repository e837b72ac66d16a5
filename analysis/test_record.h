#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/series_reader.h"

namespace shearlab::analysis {

// Everything the analysis knows of one finished test: plain inputs, whatever they came
// from (a job folder, or a results row of the database).
struct TestRecord {
  std::string test_id;
  std::string protocol;  // drained_monotonic | undrained_monotonic | undrained_cyclic |
                         // periodic_simple_shear
  std::string source;   // "DEM", or "lab" for measured data (test id "Exp-..." or summary "source")
  nlohmann::json spec;  // the resolved test spec (may be empty)
  nlohmann::json summary;    // summary.json
  std::filesystem::path h5;  // test.h5, empty when there is none
  std::optional<Series> series;
  std::vector<SnapshotInfo> snapshots;

  bool is_cyclic() const { return protocol == "undrained_cyclic"; }
  bool is_monotonic() const {
    return protocol == "drained_monotonic" || protocol == "undrained_monotonic";
  }
  bool is_drained() const { return protocol == "drained_monotonic"; }
  // summary scalars (NaN when absent)
  double number(const char* key) const;
  double e0() const { return number("e0"); }
  double sigma_z0_kPa() const { return number("sigma_z0_kPa"); }
  double csr() const { return number("csr"); }
  Snapshot load_snapshot(const SnapshotInfo& which) const { return read_snapshot(h5, which); }
};

// From a job output folder holding summary.json and (normally) test.h5. The spec comes
// from test.h5's `spec` attribute. Throws InputError for a missing or malformed summary.
TestRecord load_test_record(const std::filesystem::path& job_dir);

// From the parts a database results row holds: test id, protocol, the spec and summary
// JSON texts and the artifact paths (test.h5 is picked out of them by name).
TestRecord make_test_record(std::string test_id, std::string protocol, std::string_view spec_json,
                            std::string_view summary_json,
                            const std::vector<std::filesystem::path>& artifacts);

}  // namespace shearlab::analysis
