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
  std::string protocol;  // drained_monotonic | undrained_monotonic | undrained_cyclic (box) |
                         // periodic_simple_shear | periodic_drained_simple_shear (no walls)
  std::string source;   // "DEM", or "lab" for measured data (test id "Exp-..." or summary "source")
  nlohmann::json spec;  // the resolved test spec (may be empty)
  nlohmann::json summary;    // summary.json
  std::filesystem::path h5;  // test.h5, empty when there is none
  std::optional<Series> series;
  std::vector<SnapshotInfo> snapshots;

  bool is_cyclic() const { return protocol == "undrained_cyclic"; }
  // The wall-free periodic cell (Lees-Edwards), not the box apparatus: its end state is the
  // material's critical state without the plates' shear bands (docs/apparatus.md), so it
  // enters the critical state line, but it is not what a laboratory box measures.
  bool is_periodic() const {
    return protocol == "periodic_simple_shear" || protocol == "periodic_drained_simple_shear";
  }
  // Monotonic shear to an end state, in the box or in the periodic cell (constant volume
  // or constant sigma_zz).
  bool is_monotonic() const {
    return protocol == "drained_monotonic" || protocol == "undrained_monotonic" || is_periodic();
  }
  bool is_drained() const {
    return protocol == "drained_monotonic" || protocol == "periodic_drained_simple_shear";
  }
  // "box" or "periodic cell": which apparatus the numbers come from (lab data: "box").
  const char* apparatus() const { return is_periodic() ? "periodic cell" : "box"; }
  // summary scalars (NaN when absent)
  double number(const char* key) const;
  double e0() const { return number("e0"); }
  double sigma_z0_kPa() const { return number("sigma_z0_kPa"); }
  double csr() const { return number("csr"); }
  // The stress the test was consolidated to by its spec (consolidation.sigma_z0_kPa), which
  // names its series of tests; the summary's sigma_z0_kPa is the stress reached (within the
  // servo's tolerance) or, for lab data without a spec, the one measured.
  double nominal_sigma_z0_kPa() const;
  Snapshot load_snapshot(const SnapshotInfo& which) const { return read_snapshot(h5, which); }
};

// From a job output folder holding summary.json and (normally) test.h5. The spec comes
// from test.h5's `spec` attribute. Throws InputError for a missing or malformed summary,
// and for a test_id outside [A-Za-z0-9._-]+.
TestRecord load_test_record(const std::filesystem::path& job_dir);

// From the parts a database results row holds: test id, protocol, the spec and summary
// JSON texts and the artifact paths (test.h5 is picked out of them by name).
TestRecord make_test_record(std::string test_id, std::string protocol, std::string_view spec_json,
                            std::string_view summary_json,
                            const std::vector<std::filesystem::path>& artifacts);

}  // namespace shearlab::analysis
