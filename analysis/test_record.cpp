#include "analysis/test_record.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/errors.h"

namespace shearlab::analysis {

namespace {

nlohmann::json parse_json(std::string_view text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source, "", std::string("not valid JSON: ") + e.what());
  }
}

std::string source_of(const std::string& test_id, const nlohmann::json& summary) {
  if (summary.contains("source") && summary["source"].is_string())
    return summary["source"].get<std::string>();
  return test_id.rfind("Exp-", 0) == 0 ? "lab" : "DEM";
}

// A test id names figures, files and legend entries (gnuplot scripts among them), so it
// keeps to the campaign's pattern for ids (docs/test-spec.md), whatever wrote the summary.
void check_test_id(const std::string& id, const std::string& source) {
  const bool ok = !id.empty() && std::all_of(id.begin(), id.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
  });
  if (!ok)
    throw InputError(source, "test_id",
                     nlohmann::json(id).dump(-1, ' ', false,
                                             nlohmann::json::error_handler_t::replace) +
                         " must match [A-Za-z0-9._-]+ (letters, digits, '.', '_', '-')");
}

// Loads series and snapshot list from test.h5 when there is one.
void attach_h5(TestRecord& r) {
  if (r.h5.empty() || !std::filesystem::exists(r.h5)) {
    r.h5.clear();
    return;
  }
  r.series = read_series(r.h5);
  r.snapshots = list_snapshots(r.h5);
}

}  // namespace

double TestRecord::number(const char* key) const {
  if (summary.is_object() && summary.contains(key) && summary[key].is_number())
    return summary[key].get<double>();
  return std::numeric_limits<double>::quiet_NaN();
}

double TestRecord::nominal_sigma_z0_kPa() const {
  if (spec.is_object() && spec.contains("consolidation") && spec["consolidation"].is_object()) {
    const auto& c = spec["consolidation"];
    if (c.contains("sigma_z0_kPa") && c["sigma_z0_kPa"].is_number())
      return c["sigma_z0_kPa"].get<double>();
  }
  return sigma_z0_kPa();
}

TestRecord load_test_record(const std::filesystem::path& job_dir) {
  const auto summary_path = job_dir / "summary.json";
  std::ifstream in(summary_path);
  if (!in)
    throw InputError(summary_path.string(), "", "cannot read (is this a job output folder?)");
  std::stringstream text;
  text << in.rdbuf();
  TestRecord r;
  r.summary = parse_json(text.str(), summary_path.string());
  if (!r.summary.is_object()) throw InputError(summary_path.string(), "", "is not a JSON object");
  for (const char* key : {"test_id", "protocol"}) {
    if (!r.summary.contains(key) || !r.summary[key].is_string())
      throw InputError(summary_path.string(), key, "required string field missing");
  }
  r.test_id = r.summary["test_id"].get<std::string>();
  check_test_id(r.test_id, summary_path.string());
  r.protocol = r.summary["protocol"].get<std::string>();
  r.source = source_of(r.test_id, r.summary);
  r.h5 = job_dir / "test.h5";
  attach_h5(r);
  if (!r.h5.empty()) {
    const auto header = read_test_header(r.h5);
    if (!header.spec_json.empty())
      r.spec = parse_json(header.spec_json, r.h5.string() + ": / attribute spec");
  }
  return r;
}

TestRecord make_test_record(std::string test_id, std::string protocol, std::string_view spec_json,
                            std::string_view summary_json,
                            const std::vector<std::filesystem::path>& artifacts) {
  TestRecord r;
  r.test_id = std::move(test_id);
  check_test_id(r.test_id, "results database: test");
  r.protocol = std::move(protocol);
  if (!spec_json.empty()) r.spec = parse_json(spec_json, "results of " + r.test_id + ": spec");
  if (!summary_json.empty())
    r.summary = parse_json(summary_json, "results of " + r.test_id + ": summary");
  r.source = source_of(r.test_id, r.summary);
  for (const auto& p : artifacts)
    if (p.filename() == "test.h5") r.h5 = p;
  attach_h5(r);
  return r;
}

}  // namespace shearlab::analysis
