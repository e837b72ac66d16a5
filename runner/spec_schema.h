#pragma once
// The test-spec schema: ONE table of fields (JSON path, type, unit, range, default, doc)
// following docs/test-spec.md. It drives validation and default filling
// (runner/test_spec.h), the published JSON Schema (docs/campaign.schema.json) and the
// spec columns of the results table.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace shearlab::runner {

enum class FieldType {
  number,           // a JSON number, stored as double
  integer,          // a JSON integer
  string,           // free text matching `pattern` when given
  choice,           // one of `choices`
  number_array,     // array of numbers, each within `range`
  integer_array,    // array of integers, each within `range`
  number_or_null,   // null means "automatic"
  number_or_choice  // a number within `range`, or one of `choices`
};

struct Bound {
  double value;
  bool inclusive;
};

// An interval, printed the way errors and docs show it: "(0, 1)", "[0, 10]", ">= 1".
struct Range {
  std::optional<Bound> lo;
  std::optional<Bound> hi;
  bool contains(double x) const;
  std::string text() const;
  bool unbounded() const { return !lo && !hi; }
};

// A field applies only when the (resolved) value at `path` is one of `values`.
struct Condition {
  std::string path;
  std::vector<std::string> values;
};

struct SpecField {
  std::string path;  // dotted JSON path inside a spec, e.g. "shear.csr"
  FieldType type;
  std::string unit;  // "kPa", "mm", "s", "-" (the unit is also in the name)
  Range range;
  std::vector<std::string> choices;
  bool required = false;         // required where it applies
  nlohmann::json default_value;  // used where it applies and is absent (null: none)
  bool has_default = false;
  std::optional<Condition> when;
  std::string pattern;  // ECMAScript regex for strings, anchored
  std::string doc;
};

// Every field of a test spec, in an order where each condition's field comes first.
const std::vector<SpecField>& test_spec_fields();

// The objects that group fields ("material", "psd", ...), derived from the table.
std::vector<std::string> test_spec_objects();

// The field at a dotted path, or nullptr.
const SpecField* find_spec_field(const std::string& path);

// JSON-path text of a dotted spec path, with a prefix: ("tests[3]", "shear.csr") ->
// "tests[3].shear.csr".
std::string join_path(const std::string& prefix, const std::string& path);

}  // namespace shearlab::runner
