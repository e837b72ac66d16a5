#pragma once
// Resolving a test spec (docs/test-spec.md): validate a partial spec against the schema
// table (runner/spec_schema.h), fill every default, and identify it by a hash.
// `shearlab sim TEST.json` and the campaign expansion both go through here.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace shearlab::runner {

// One problem found in a spec: the JSON path and what is wrong, e.g.
// {"tests[3].shear.csr", "1.4 is outside (0, 1)"}.
struct SpecIssue {
  std::string path;
  std::string message;
};

struct ResolveOptions {
  // Relative "path" fields (psd/sphericity of kind "file") resolve against this folder.
  std::filesystem::path base_dir;
  // If not empty, a resolved file must lie inside one of these folders.
  std::vector<std::filesystem::path> allowed_roots;
  // Prefix of every JSON path in the issues, e.g. "tests[3]".
  std::string path_prefix;
};

// Validates `partial` and returns the resolved spec; problems are appended to `issues`
// (all of them, not only the first). The result is meaningful only if no issue was added.
nlohmann::json resolve_test_spec(const nlohmann::json& partial, const ResolveOptions& options,
                                 std::vector<SpecIssue>& issues);

// Validates and fills defaults; throws InputError(source, path of the first problem,
// every problem one per line) if anything is wrong. Relative file paths resolve against
// the folder of `source`. Returns the fully resolved spec.
nlohmann::json resolve_test_spec(const nlohmann::json& partial, const std::string& source);

// Throws InputError listing every issue ("<source>: <path>: <message>", one per line);
// does nothing if there are none.
void throw_if_issues(const std::string& source, const std::vector<SpecIssue>& issues);

// The canonical serialisation: sorted keys, no whitespace (nlohmann's dump()).
std::string canonical_json(const nlohmann::json& spec);

// The version that enters job identity: the project's semantic version.
std::string engine_version();

// Job identity: SHA-256 of canonical_json(resolved spec) + '\n' + engine_version.
std::string spec_hash(const nlohmann::json& resolved_spec, std::string_view engine_version);
std::string spec_hash(const nlohmann::json& resolved_spec);

// Overlays `overlay` onto `base` recursively (objects merge, everything else replaces).
nlohmann::json merge_partial(nlohmann::json base, const nlohmann::json& overlay);

}  // namespace shearlab::runner
