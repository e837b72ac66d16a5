#include "runner/test_spec.h"

#include <cmath>
#include <cstdint>
#include <optional>
#include <regex>
#include <set>

#include "core/errors.h"
#include "core/version.h"
#include "runner/sha256.h"
#include "runner/spec_schema.h"

namespace shearlab::runner {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json::json_pointer pointer(const std::string& dotted) {
  std::string p = "/" + dotted;
  for (auto& c : p) {
    if (c == '.') c = '/';
  }
  return json::json_pointer(p);
}

const json* lookup(const json& doc, const std::string& dotted) {
  const auto ptr = pointer(dotted);
  return doc.contains(ptr) ? &doc.at(ptr) : nullptr;
}

std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

class Resolver {
 public:
  Resolver(const ResolveOptions& options, std::vector<SpecIssue>& issues)
      : opt_(options), issues_(issues) {}

  json run(const json& partial) {
    if (!partial.is_object()) {
      issue("", "a test spec must be a JSON object, got " + partial.dump());
      return json::object();
    }
    check_unknown(partial);
    json out = json::object();
    for (const auto& f : test_spec_fields()) resolve_field(f, partial, out);
    check_relations(out);
    return out;
  }

 private:
  void issue(const std::string& path, std::string message) {
    issues_.push_back({join_path(opt_.path_prefix, path), std::move(message)});
  }

  void check_unknown(const json& partial) {
    const auto objects = test_spec_objects();
    const std::set<std::string> object_names(objects.begin(), objects.end());
    for (const auto& [key, value] : partial.items()) {
      if (find_spec_field(key)) continue;
      if (!object_names.count(key)) {
        issue(key, "unknown field");
        continue;
      }
      if (!value.is_object()) {
        issue(key, "expected an object, got " + value.dump());
        continue;
      }
      for (const auto& [sub, ignored] : value.items()) {
        (void)ignored;
        if (!find_spec_field(key + "." + sub)) issue(key + "." + sub, "unknown field");
      }
    }
  }

  bool applies(const SpecField& f, const json& out, std::string* why) const {
    if (!f.when) return true;
    const json* v = lookup(out, f.when->path);
    const std::string actual =
        v && v->is_string() ? v->get<std::string>() : (v ? v->dump() : "unset");
    for (const auto& allowed : f.when->values) {
      if (actual == allowed) return true;
    }
    if (why)
      *why = "only allowed when " + f.when->path + " is " + joined(f.when->values, " or ") +
             " (it is " + actual + ")";
    return false;
  }

  void resolve_field(const SpecField& f, const json& partial, json& out) {
    const json* given = nullptr;
    {
      const auto ptr = pointer(f.path);
      // A parent that is not an object was reported by check_unknown already.
      const auto dot = f.path.find('.');
      const bool parent_ok =
          dot == std::string::npos || (partial.contains(f.path.substr(0, dot)) &&
                                       partial.at(f.path.substr(0, dot)).is_object());
      if (parent_ok && partial.contains(ptr)) given = &partial.at(ptr);
    }
    std::string why;
    if (!applies(f, out, &why)) {
      if (given) issue(f.path, why);
      return;
    }
    if (!given) {
      if (f.required) {
        issue(f.path, "is required" + (f.unit == "-" ? std::string() : " (" + f.unit + ")") +
                          (f.range.unbounded() ? std::string() : ", in " + f.range.text()));
      } else if (f.has_default) {
        out[pointer(f.path)] = f.default_value;
      }
      return;
    }
    json value;
    if (check_value(f, *given, f.path, value)) out[pointer(f.path)] = value;
  }

  bool check_number(const SpecField& f, const json& v, const std::string& path, json& value) {
    if (!v.is_number()) {
      issue(path, "expected a number, got " + v.dump());
      return false;
    }
    const double x = v.get<double>();
    if (!f.range.contains(x)) {
      issue(path, v.dump() + " is outside " + f.range.text());
      return false;
    }
    value = x;  // canonical: 200 and 200.0 hash the same
    return true;
  }

  // Compared as integers, not through a double: 2^53 + 1 would round to 2^53, and a double
  // of 2^63 or more has no int64 to convert to. Beyond 2^53 - 1 no field's range reaches.
  bool check_integer(const SpecField& f, const json& v, const std::string& path, json& value) {
    constexpr std::int64_t kExact = (std::int64_t{1} << 53) - 1;
    const bool integral =
        v.is_number_integer() || (v.is_number_float() && std::isfinite(v.get<double>()) &&
                                  std::floor(v.get<double>()) == v.get<double>());
    if (!integral) {
      issue(path, "expected an integer, got " + v.dump());
      return false;
    }
    std::optional<std::int64_t> n;
    if (v.is_number_unsigned()) {
      if (v.get<std::uint64_t>() <= static_cast<std::uint64_t>(kExact)) n = v.get<std::int64_t>();
    } else if (v.is_number_integer()) {
      const std::int64_t i = v.get<std::int64_t>();
      if (i >= -kExact && i <= kExact) n = i;
    } else if (std::abs(v.get<double>()) <= static_cast<double>(kExact)) {
      n = static_cast<std::int64_t>(v.get<double>());
    }
    if (!n || !f.range.contains(static_cast<double>(*n))) {
      issue(path, v.dump() + " is outside " + f.range.text());
      return false;
    }
    value = *n;
    return true;
  }

  bool check_value(const SpecField& f, const json& v, const std::string& path, json& value) {
    switch (f.type) {
      case FieldType::number:
        return check_number(f, v, path, value);
      case FieldType::integer:
        return check_integer(f, v, path, value);
      case FieldType::number_or_null:
        if (v.is_null()) {
          value = nullptr;
          return true;
        }
        return check_number(f, v, path, value);
      case FieldType::string: {
        if (!v.is_string()) {
          issue(path, "expected a string, got " + v.dump());
          return false;
        }
        const auto s = v.get<std::string>();
        if (s.empty() || (!f.pattern.empty() && !std::regex_match(s, std::regex(f.pattern)))) {
          issue(path,
                v.dump() + " must match " + (f.pattern.empty() ? std::string(".+") : f.pattern));
          return false;
        }
        value = s;
        return true;
      }
      case FieldType::choice:
      case FieldType::number_or_choice: {
        if (f.type == FieldType::number_or_choice && v.is_number())
          return check_number(f, v, path, value);
        if (v.is_string()) {
          for (const auto& c : f.choices) {
            if (v.get<std::string>() == c) {
              value = c;
              return true;
            }
          }
        }
        issue(path,
              v.dump() + " is not one of " + joined(f.choices, " | ") +
                  (f.type == FieldType::number_or_choice ? " or a number " + f.range.text() : ""));
        return false;
      }
      case FieldType::number_array:
      case FieldType::integer_array: {
        if (!v.is_array()) {
          issue(path, "expected an array, got " + v.dump());
          return false;
        }
        bool ok = true;
        value = json::array();
        for (std::size_t i = 0; i < v.size(); ++i) {
          json item;
          const auto item_path = path + "[" + std::to_string(i) + "]";
          const bool good = f.type == FieldType::number_array
                                ? check_number(f, v[i], item_path, item)
                                : check_integer(f, v[i], item_path, item);
          ok = ok && good;
          value.push_back(item);
        }
        return ok;
      }
    }
    return false;
  }

  // A cumulative distribution given as two arrays: abscissae strictly increasing,
  // fractions non-decreasing and ending at 1.
  void check_table(const json& out, const std::string& xs_path, const std::string& fs_path) {
    const json* xs = lookup(out, xs_path);
    const json* fr = lookup(out, fs_path);
    if (!xs || !fr) return;
    if (xs->size() < 2)
      issue(xs_path, "needs at least 2 entries, has " + std::to_string(xs->size()));
    if (xs->size() != fr->size()) {
      issue(fs_path, "has " + std::to_string(fr->size()) + " entries but " + xs_path + " has " +
                         std::to_string(xs->size()));
      return;
    }
    for (std::size_t i = 1; i < xs->size(); ++i) {
      if ((*xs)[i].get<double>() <= (*xs)[i - 1].get<double>()) {
        issue(xs_path + "[" + std::to_string(i) + "]",
              (*xs)[i].dump() + " must be greater than the entry before");
      }
      if ((*fr)[i].get<double>() < (*fr)[i - 1].get<double>()) {
        issue(fs_path + "[" + std::to_string(i) + "]",
              (*fr)[i].dump() + " must not be below the entry before");
      }
    }
    if (!fr->empty() && fr->back().get<double>() != 1.0) {
      issue(fs_path + "[" + std::to_string(fr->size() - 1) + "]",
            fr->back().dump() + " must be 1 (the last entry)");
    }
  }

  void check_order(const json& out, const std::string& lo_path, const std::string& hi_path) {
    const json* lo = lookup(out, lo_path);
    const json* hi = lookup(out, hi_path);
    if (lo && hi && hi->get<double>() < lo->get<double>()) {
      issue(hi_path, hi->dump() + " is below " + lo_path + " (" + lo->dump() + ")");
    }
  }

  void check_file(json& out, const std::string& path_field) {
    const json* p = lookup(out, path_field);
    if (!p) return;
    fs::path file(p->get<std::string>());
    if (file.is_relative())
      file = (opt_.base_dir.empty() ? fs::current_path() : opt_.base_dir) / file;
    file = fs::weakly_canonical(file);
    if (!opt_.allowed_roots.empty()) {
      bool inside = false;
      for (const auto& root : opt_.allowed_roots) {
        const auto rel = file.lexically_relative(fs::weakly_canonical(root));
        if (!rel.empty() && *rel.begin() != "..") inside = true;
      }
      if (!inside) {
        std::vector<std::string> roots;
        for (const auto& r : opt_.allowed_roots) roots.push_back(fs::weakly_canonical(r).string());
        issue(path_field, p->dump() + " resolves to " + file.string() +
                              ", outside the allowed folders (" + joined(roots, ", ") + ")");
        return;
      }
    }
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      issue(path_field, p->dump() + ": no such file (" + file.string() + ")");
      return;
    }
    out[pointer(path_field)] = file.string();  // the job runs elsewhere: pass an absolute path
    // The file's content is part of the job's identity, and a job must not run with a
    // file that changed after its spec was made.
    const std::string sha_field = path_field.substr(0, path_field.find('.')) + ".file_sha256";
    const std::string actual = sha256_file_hex(file);
    if (const json* given = lookup(out, sha_field); given && given->get<std::string>() != actual) {
      issue(sha_field, "the file " + file.string() +
                           " has changed since the spec was made (its SHA-256 is " + actual + ")");
      return;
    }
    out[pointer(sha_field)] = actual;
  }

  void check_relations(json& out) {
    check_order(out, "psd.d_min_mm", "psd.d_max_mm");
    check_table(out, "psd.d_mm", "psd.passing");
    check_order(out, "sphericity.min", "sphericity.max");
    check_table(out, "sphericity.s", "sphericity.cdf");
    check_file(out, "psd.path");
    check_file(out, "sphericity.path");
  }

  const ResolveOptions& opt_;
  std::vector<SpecIssue>& issues_;
};

}  // namespace

nlohmann::json resolve_test_spec(const nlohmann::json& partial, const ResolveOptions& options,
                                 std::vector<SpecIssue>& issues) {
  return Resolver(options, issues).run(partial);
}

void throw_if_issues(const std::string& source, const std::vector<SpecIssue>& issues) {
  if (issues.empty()) return;
  // First problem as InputError's field/message; the rest on following lines, each in
  // the same "<source>: <path>: <message>" form.
  std::string message = issues.front().message;
  for (std::size_t i = 1; i < issues.size(); ++i) {
    message += "\n" + source + (source.empty() ? "" : ": ") + issues[i].path +
               (issues[i].path.empty() ? "" : ": ") + issues[i].message;
  }
  throw InputError(source, issues.front().path, message);
}

nlohmann::json resolve_test_spec(const nlohmann::json& partial, const std::string& source) {
  ResolveOptions options;
  options.base_dir = std::filesystem::path(source).parent_path();
  std::vector<SpecIssue> issues;
  auto resolved = resolve_test_spec(partial, options, issues);
  throw_if_issues(source, issues);
  return resolved;
}

std::string canonical_json(const nlohmann::json& spec) { return spec.dump(); }

std::string engine_version() { return std::string(shearlab::version()); }

std::string spec_hash(const nlohmann::json& resolved_spec, std::string_view version) {
  return sha256_hex(canonical_json(resolved_spec) + "\n" + std::string(version));
}

std::string spec_hash(const nlohmann::json& resolved_spec) {
  return spec_hash(resolved_spec, engine_version());
}

nlohmann::json merge_partial(nlohmann::json base, const nlohmann::json& overlay) {
  if (!base.is_object() || !overlay.is_object()) return overlay;
  for (const auto& [key, value] : overlay.items()) {
    if (base.contains(key) && base[key].is_object() && value.is_object()) {
      base[key] = merge_partial(base[key], value);
    } else {
      base[key] = value;
    }
  }
  return base;
}

}  // namespace shearlab::runner
