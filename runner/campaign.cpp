#include "runner/campaign.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "core/errors.h"
#include "runner/sha256.h"
#include "runner/spec_schema.h"

namespace shearlab::runner {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::regex kName("[A-Za-z0-9._-]+");

json::json_pointer pointer(const std::string& dotted) {
  std::string p = "/" + dotted;
  for (auto& c : p) {
    if (c == '.') c = '/';
  }
  return json::json_pointer(p);
}

bool has_path(const json& doc, const std::string& dotted) {
  if (!doc.is_object() || dotted.empty()) return false;
  try {
    return doc.contains(pointer(dotted));
  } catch (const json::exception&) {
    return false;
  }
}

// Strips array indices: "numerics.snapshot_gammas[1]" -> "numerics.snapshot_gammas".
std::string field_of(const std::string& path) {
  const auto bracket = path.find('[');
  return bracket == std::string::npos ? path : path.substr(0, bracket);
}

// Numbers in generated test ids lose their decimal point, as the paper's ids do:
// 0.12 -> "012", 200 -> "200".
std::string id_text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  std::string s;
  if (v.is_number_integer()) {
    s = std::to_string(v.get<std::int64_t>());
  } else {
    std::ostringstream o;
    o << v.get<double>();
    s = o.str();
  }
  s.erase(std::remove(s.begin(), s.end(), '.'), s.end());
  return s;
}

class Expander {
 public:
  Expander(const fs::path& source, const CampaignOptions& options, std::vector<SpecIssue>& issues)
      : source_(source), issues_(issues) {
    spec_options_.base_dir = source.parent_path();
    spec_options_.allowed_roots.push_back(source.parent_path());
    for (const auto& f : options.allowed_folders) {
      spec_options_.allowed_roots.push_back(f.is_relative() ? source.parent_path() / f : f);
    }
  }

  Campaign run(const json& doc) {
    Campaign c;
    c.source = source_;
    c.document = doc;
    c.campaign_hash = sha256_hex(doc.dump());
    if (!doc.is_object()) {
      issue("", "a campaign must be a JSON object");
      return c;
    }
    const std::set<std::string> known(campaign_keys().begin(), campaign_keys().end());
    for (const auto& [key, value] : doc.items()) {
      (void)value;
      if (!known.count(key)) issue(key, "unknown field");
    }
    c.name = required_string(doc, "name", true);
    if (doc.contains("description")) c.description = required_string(doc, "description", false);
    if (doc.contains("max_attempts")) {
      const auto& m = doc["max_attempts"];
      if (!m.is_number_integer() || m.get<std::int64_t>() < 1 || m.get<std::int64_t>() > 100) {
        issue("max_attempts", m.dump() + " is outside [1, 100] (an integer)");
      } else {
        c.max_attempts = m.get<int>();
      }
    }
    read_allowed(doc);
    read_csl(doc);
    read_seeds(doc);
    if (doc.contains("defaults")) {
      defaults_ = doc["defaults"];
      if (!defaults_.is_object()) {
        issue("defaults", "expected an object, got " + defaults_.dump());
        defaults_ = json::object();
      } else {
        check_entry_keys(defaults_, "defaults");
      }
    }
    bool any = false;
    if (doc.contains("tests")) {
      const auto& tests = doc["tests"];
      if (!tests.is_array()) {
        issue("tests", "expected an array of tests");
      } else {
        for (std::size_t i = 0; i < tests.size(); ++i) {
          const std::string where = "tests[" + std::to_string(i) + "]";
          if (!tests[i].is_object()) {
            issue(where, "expected an object, got " + tests[i].dump());
            continue;
          }
          any = true;
          add_test(c, tests[i], where, {}, where);
        }
      }
    }
    if (doc.contains("matrix")) {
      const auto& matrix = doc["matrix"];
      if (!matrix.is_array()) {
        issue("matrix", "expected an array of expansions");
      } else {
        for (std::size_t k = 0; k < matrix.size(); ++k) any = expand_matrix(c, matrix[k], k) || any;
      }
    }
    if (!any) issue("tests", "a campaign needs at least one test (tests or matrix)");
    check_unique_ids(c);
    return c;
  }

 private:
  void issue(const std::string& path, std::string message) {
    for (const auto& i : issues_) {
      if (i.path == path && i.message == message) return;  // one default, many tests
    }
    issues_.push_back({path, std::move(message)});
  }

  std::string required_string(const json& doc, const std::string& key, bool name_like) {
    if (!doc.contains(key)) {
      issue(key, "is required");
      return {};
    }
    const auto& v = doc[key];
    if (!v.is_string() || (name_like && !std::regex_match(v.get<std::string>(), kName))) {
      issue(key, v.dump() + (name_like ? " must be a string matching [A-Za-z0-9._-]+"
                                       : " must be a string"));
      return {};
    }
    return v.get<std::string>();
  }

  void read_allowed(const json& doc) {
    if (!doc.contains("allowed_folders")) return;
    const auto& a = doc["allowed_folders"];
    if (!a.is_array()) {
      issue("allowed_folders", "expected an array of folder paths");
      return;
    }
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!a[i].is_string()) {
        issue("allowed_folders[" + std::to_string(i) + "]",
              "expected a string, got " + a[i].dump());
        continue;
      }
      fs::path p(a[i].get<std::string>());
      spec_options_.allowed_roots.push_back(p.is_relative() ? source_.parent_path() / p : p);
    }
  }

  void read_csl(const json& doc) {
    if (!doc.contains("csl")) return;
    const auto& csl = doc["csl"];
    if (!csl.is_object()) {
      issue("csl", "expected an object {Gamma, gamma, exponent}");
      return;
    }
    for (const auto& [key, value] : csl.items()) {
      (void)value;
      if (key != "Gamma" && key != "gamma" && key != "exponent")
        issue("csl." + key, "unknown field");
    }
    auto number = [&](const char* key, double lo, double hi,
                      std::optional<double> fallback) -> double {
      if (!csl.contains(key)) {
        if (fallback) return *fallback;
        issue(std::string("csl.") + key, "is required");
        return 0;
      }
      const auto& v = csl[key];
      if (!v.is_number() || !(v.get<double>() > lo && v.get<double>() < hi)) {
        issue(std::string("csl.") + key, v.dump() + " is outside (" +
                                             std::to_string(lo).substr(0, 4) + ", " +
                                             std::to_string(hi).substr(0, 4) + ")");
        return 0;
      }
      return v.get<double>();
    };
    csl_ = Csl{number("Gamma", 0, 5, std::nullopt), number("gamma", -1, 1, std::nullopt),
               number("exponent", 0, 2, 0.7)};
  }

  void read_seeds(const json& doc) {
    if (!doc.contains("seeds")) return;
    const auto& s = doc["seeds"];
    if (!s.is_array() || s.empty()) {
      issue("seeds", "expected a non-empty array of integers >= 0");
      return;
    }
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!s[i].is_number_integer() || s[i].get<std::int64_t>() < 0) {
        issue("seeds[" + std::to_string(i) + "]", s[i].dump() + " is not an integer >= 0");
      } else {
        seeds_.push_back(s[i].get<std::int64_t>());
      }
    }
  }

  // Campaign-only keys of an entry (psi0, reference) are checked here; the rest is the
  // resolver's business.
  void check_entry_keys(const json& entry, const std::string& where) {
    if (entry.contains("psi0")) {
      const auto& p = entry["psi0"];
      if (!p.is_number() || !(p.get<double>() > -1 && p.get<double>() < 1)) {
        issue(where + ".psi0", p.dump() + " is outside (-1, 1)");
      } else if (!csl_) {
        issue(where + ".psi0", "a psi0 target needs the campaign's csl {Gamma, gamma, exponent}");
      }
    }
    if (entry.contains("reference")) {
      const auto& r = entry["reference"];
      if (!r.is_object()) {
        issue(where + ".reference", "expected an object");
        return;
      }
      for (const auto& [key, value] : r.items()) {
        const bool text = key == "source" || key == "test_id";
        const auto& keys = reference_keys();
        if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
          issue(where + ".reference." + key, "unknown field");
        } else if (text ? !value.is_string() : !(value.is_number() || value.is_null())) {
          issue(
              where + ".reference." + key,
              "expected " + std::string(text ? "a string" : "a number") + ", got " + value.dump());
        }
      }
    }
  }

  // Maps a resolver issue to the place in the file the value came from.
  std::string origin_of(const std::string& spec_path, const json& entry, const std::string& where,
                        const std::map<std::string, std::string>& axis_origins) {
    const auto f = field_of(spec_path);
    if (auto it = axis_origins.find(f); it != axis_origins.end()) return it->second;
    if (has_path(entry, f) || spec_path.empty()) return join_path(where, spec_path);
    if (has_path(defaults_, f)) return join_path("defaults", spec_path);
    return join_path(where, spec_path);
  }

  void add_test(Campaign& c, const json& entry, const std::string& where,
                const std::map<std::string, std::string>& axis_origins, std::string origin) {
    check_entry_keys(entry, where);
    json partial = merge_partial(defaults_, entry);
    std::optional<json> reference;
    if (partial.contains("reference") && partial["reference"].is_object())
      reference = partial["reference"];
    std::optional<double> psi0;
    if (entry.contains("psi0") && entry["psi0"].is_number()) {
      psi0 = entry["psi0"].get<double>();
      if (has_path(entry, "specimen.e0"))
        issue(where + ".psi0", "give either psi0 or specimen.e0, not both");
    } else if (!has_path(entry, "specimen.e0") && defaults_.contains("psi0") &&
               defaults_["psi0"].is_number()) {
      psi0 = defaults_["psi0"].get<double>();
    }
    partial.erase("psi0");
    partial.erase("reference");
    if (psi0 && csl_ && has_path(partial, "consolidation.sigma_z0_kPa") &&
        partial["consolidation"]["sigma_z0_kPa"].is_number()) {
      // paper eq. 1: e_cs = Gamma + gamma (sigma'_z / 100 kPa)^0.7; psi0 = e0 - e_cs
      const double sigma = partial["consolidation"]["sigma_z0_kPa"].get<double>();
      const double e_cs =
          csl_->Gamma + csl_->gamma * std::pow(std::max(sigma, 0.0) / 100.0, csl_->exponent);
      partial["specimen"]["e0"] = std::round((*psi0 + e_cs) * 1e6) / 1e6;
    }
    if (!seeds_.empty()) {
      // `seeds` overwrites the seed: with both given, tests under different ids would run
      // the same simulation. Reported once, at the place the seed was given.
      std::string seed_at;
      if (auto it = axis_origins.find("seed"); it != axis_origins.end()) {
        seed_at = it->second.substr(0, it->second.rfind('['));
      } else if (has_path(entry, "seed")) {
        seed_at = join_path(where, "seed");
      } else if (has_path(defaults_, "seed")) {
        seed_at = "defaults.seed";
      }
      if (!seed_at.empty()) {
        issue(seed_at,
              "the campaign's seeds also set the seed (each would be overridden): give "
              "either seeds or seed, not both");
        return;
      }
    }
    const std::vector<std::int64_t> seeds = seeds_.empty() ? std::vector<std::int64_t>{-1} : seeds_;
    for (const auto seed : seeds) {
      json p = partial;
      if (seed >= 0) {
        p["seed"] = seed;
        if (seeds.size() > 1 && p.contains("test_id") && p["test_id"].is_string()) {
          p["test_id"] = p["test_id"].get<std::string>() + "-s" + std::to_string(seed);
        }
      }
      std::vector<SpecIssue> spec_issues;
      auto spec = resolve_test_spec(p, spec_options_, spec_issues);
      for (const auto& i : spec_issues)
        issue(origin_of(i.path, entry, where, axis_origins), i.message);
      if (!spec_issues.empty()) continue;
      CampaignJob job;
      job.origin = origin;
      job.test_id = spec["test_id"].get<std::string>();
      job.protocol = spec["protocol"].get<std::string>();
      job.reference = reference;
      job.job_hash = spec_hash(spec);
      job.spec = std::move(spec);
      c.jobs.push_back(std::move(job));
    }
  }

  bool expand_matrix(Campaign& c, const json& m, std::size_t k) {
    const std::string where = "matrix[" + std::to_string(k) + "]";
    if (!m.is_object()) {
      issue(where, "expected an object {id, test, axes}");
      return false;
    }
    for (const auto& [key, value] : m.items()) {
      (void)value;
      if (key != "id" && key != "test" && key != "axes") issue(where + "." + key, "unknown field");
    }
    if (!m.contains("id") || !m["id"].is_string()) {
      issue(where + ".id",
            "is required: a test id template such as "
            "\"DEM-CSS-U-{consolidation.sigma_z0_kPa}-{shear.csr}\"");
      return false;
    }
    const json base = m.contains("test") ? m["test"] : json::object();
    if (!base.is_object()) {
      issue(where + ".test", "expected an object (a partial test spec)");
      return false;
    }
    if (!m.contains("axes") || !m["axes"].is_object() || m["axes"].empty()) {
      issue(where + ".axes", "is required: an object of spec path -> array of values");
      return false;
    }
    std::vector<std::pair<std::string, json>> axes;
    for (const auto& [path, values] : m["axes"].items()) {
      if (!find_spec_field(path) || path == "test_id") {
        issue(where + ".axes." + path, "is not a field of the test spec");
        return false;
      }
      if (!values.is_array() || values.empty()) {
        issue(where + ".axes." + path, "expected a non-empty array of values");
        return false;
      }
      axes.emplace_back(path, values);
    }
    // Cartesian product, first axis slowest.
    std::vector<std::size_t> index(axes.size(), 0);
    int n = 0;
    for (;;) {
      json entry = base;
      std::string id = m["id"].get<std::string>();
      std::map<std::string, std::string> origins;
      for (std::size_t a = 0; a < axes.size(); ++a) {
        const auto& [path, values] = axes[a];
        entry[pointer(path)] = values[index[a]];
        origins[path] = where + ".axes." + path + "[" + std::to_string(index[a]) + "]";
        const std::string placeholder = "{" + path + "}";
        for (auto pos = id.find(placeholder); pos != std::string::npos;
             pos = id.find(placeholder)) {
          id.replace(pos, placeholder.size(), id_text(values[index[a]]));
        }
      }
      entry["test_id"] = id;
      origins["test_id"] = where + ".id";
      add_test(c, entry, where + ".test", origins, where + " #" + std::to_string(n++));
      std::size_t a = axes.size();
      while (a > 0) {
        --a;
        if (++index[a] < axes[a].second.size()) break;
        index[a] = 0;
        if (a == 0) return true;
      }
      if (axes.empty()) return true;
    }
  }

  void check_unique_ids(const Campaign& c) {
    std::map<std::string, std::string> seen;
    for (const auto& j : c.jobs) {
      auto [it, inserted] = seen.emplace(j.test_id, j.origin);
      if (!inserted)
        issue(j.origin + ".test_id", "\"" + j.test_id + "\" is also the id of " + it->second);
    }
  }

  struct Csl {
    double Gamma, gamma, exponent;
  };

  fs::path source_;
  std::vector<SpecIssue>& issues_;
  ResolveOptions spec_options_;
  json defaults_ = json::object();
  std::optional<Csl> csl_;
  std::vector<std::int64_t> seeds_;
};

}  // namespace

const std::vector<std::string>& campaign_keys() {
  static const std::vector<std::string> keys = {
      "name",  "description", "allowed_folders", "max_attempts", "csl",
      "seeds", "defaults",    "tests",           "matrix",       "$schema"};
  return keys;
}

const std::vector<std::string>& campaign_test_extra_keys() {
  static const std::vector<std::string> keys = {"psi0", "reference"};
  return keys;
}

const std::vector<std::string>& reference_keys() {
  static const std::vector<std::string> keys = {"source", "test_id",      "e0",
                                                "psi0",   "sigma_z0_kPa", "csr"};
  return keys;
}

Campaign expand_campaign(const nlohmann::json& document, const std::filesystem::path& source,
                         const CampaignOptions& options, std::vector<SpecIssue>& issues) {
  return Expander(std::filesystem::absolute(source), options, issues).run(document);
}

Campaign load_campaign(const std::filesystem::path& file, const CampaignOptions& options) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "cannot open the campaign file");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(file.string(), "", std::string("not valid JSON: ") + e.what());
  }
  std::vector<SpecIssue> issues;
  auto campaign = expand_campaign(doc, file, options, issues);
  throw_if_issues(file.string(), issues);
  return campaign;
}

}  // namespace shearlab::runner
