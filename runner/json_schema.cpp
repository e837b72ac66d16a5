#include "runner/json_schema.h"

#include <initializer_list>
#include <map>
#include <string_view>

#include "runner/campaign.h"
#include "runner/spec_schema.h"

namespace shearlab::runner {
namespace {

using nlohmann::json;

void add_range(json& s, const Range& r) {
  if (r.lo) s[r.lo->inclusive ? "minimum" : "exclusiveMinimum"] = r.lo->value;
  if (r.hi) s[r.hi->inclusive ? "maximum" : "exclusiveMaximum"] = r.hi->value;
}

json field_schema(const SpecField& f) {
  json s;
  json number = {{"type", "number"}};
  add_range(number, f.range);
  switch (f.type) {
    case FieldType::number:
      s = number;
      break;
    case FieldType::integer:
      s = {{"type", "integer"}};
      add_range(s, f.range);
      break;
    case FieldType::string:
      s = {{"type", "string"}, {"minLength", 1}};
      if (!f.pattern.empty()) s["pattern"] = "^" + f.pattern + "$";
      break;
    case FieldType::choice:
      s = {{"enum", f.choices}};
      break;
    case FieldType::number_array:
      s = {{"type", "array"}, {"items", number}};
      break;
    case FieldType::integer_array: {
      json item = {{"type", "integer"}};
      add_range(item, f.range);
      s = {{"type", "array"}, {"items", item}};
      break;
    }
    case FieldType::number_or_null:
      s = {{"oneOf", {number, {{"type", "null"}}}}};
      break;
    case FieldType::number_or_choice:
      s = {{"oneOf", {number, {{"enum", f.choices}}}}};
      break;
  }
  std::string doc = f.doc;
  if (f.unit != "-") doc += " [" + f.unit + "]";
  if (f.when) {
    doc += "; only when " + f.when->path + " is";
    for (const auto& v : f.when->values) doc += " " + v;
  }
  if (f.required) doc += "; required";
  s["description"] = doc;
  if (f.has_default) s["default"] = f.default_value;
  return s;
}

}  // namespace

json test_spec_json_schema() {
  json schema = {
      {"type", "object"}, {"additionalProperties", false}, {"properties", json::object()}};
  std::map<std::string, json> objects;
  for (const auto& f : test_spec_fields()) {
    const auto dot = f.path.find('.');
    if (dot == std::string::npos) {
      schema["properties"][f.path] = field_schema(f);
      continue;
    }
    auto& obj = objects[f.path.substr(0, dot)];
    if (obj.is_null())
      obj = {{"type", "object"}, {"additionalProperties", false}, {"properties", json::object()}};
    obj["properties"][f.path.substr(dot + 1)] = field_schema(f);
  }
  for (auto& [name, obj] : objects) schema["properties"][name] = obj;
  return schema;
}

json campaign_json_schema() {
  json spec = test_spec_json_schema();
  // A campaign entry: a partial spec plus the campaign-only keys.
  json reference = {
      {"type", "object"},
      {"additionalProperties", false},
      {"description", "the paper's values for this test (not part of the job identity)"},
      {"properties",
       {{"source", {{"type", "string"}}},
        {"test_id", {{"type", "string"}}},
        {"e0", {{"type", {"number", "null"}}}},
        {"psi0", {{"type", {"number", "null"}}}},
        {"sigma_z0_kPa", {{"type", {"number", "null"}}}},
        {"csr", {{"type", {"number", "null"}}}}}}};
  json entry = spec;
  entry["properties"]["psi0"] = {
      {"type", "number"},
      {"exclusiveMinimum", -1},
      {"exclusiveMaximum", 1},
      {"description",
       "target state parameter; e0 = psi0 + e_cs(sigma_z0) from the campaign's csl"}};
  entry["properties"]["reference"] = reference;
  json name = {{"type", "string"}, {"pattern", "^[A-Za-z0-9._-]+$"}};
  json schema = {
      {"$schema", "https://json-schema.org/draft/2020-12/schema"},
      {"$id", "https://shearlab.invalid/campaign.schema.json"},
      {"title", "shearlab campaign"},
      {"description",
       "Generated from runner/spec_schema.cpp by `shearlab campaign schema`; do not edit by hand."},
      {"type", "object"},
      {"additionalProperties", false},
      {"required", {"name"}},
      {"$defs", {{"entry", entry}}},
      {"properties",
       {{"$schema", {{"type", "string"}}},
        {"name", name},
        {"description", {{"type", "string"}}},
        {"allowed_folders",
         {{"type", "array"},
          {"items", {{"type", "string"}}},
          {"description",
           "extra folders (relative to the campaign file) that file paths may point into"}}},
        {"max_attempts", {{"type", "integer"}, {"minimum", 1}, {"maximum", 100}}},
        {"csl",
         {{"type", "object"},
          {"additionalProperties", false},
          {"required", {"Gamma", "gamma"}},
          {"description",
           "critical state line e_cs = Gamma + gamma (sigma_z/100 kPa)^exponent (paper eq. 1), for "
           "psi0 targets"},
          {"properties",
           {{"Gamma", {{"type", "number"}, {"exclusiveMinimum", 0}, {"exclusiveMaximum", 5}}},
            {"gamma", {{"type", "number"}, {"exclusiveMinimum", -1}, {"exclusiveMaximum", 1}}},
            {"exponent",
             {{"type", "number"},
              {"exclusiveMinimum", 0},
              {"exclusiveMaximum", 2},
              {"default", 0.7}}}}}}},
        {"seeds",
         {{"type", "array"},
          {"minItems", 1},
          {"items", {{"type", "integer"}, {"minimum", 0}}},
          {"description", "repeat every test once per seed; with several seeds ids get -s<seed>"}}},
        {"defaults", {{"$ref", "#/$defs/entry"}}},
        {"tests", {{"type", "array"}, {"items", {{"$ref", "#/$defs/entry"}}}}},
        {"matrix",
         {{"type", "array"},
          {"items",
           {{"type", "object"},
            {"additionalProperties", false},
            {"required", {"id", "axes"}},
            {"properties",
             {{"id",
               {{"type", "string"},
                {"description",
                 "test id template; {spec.path} is replaced by the value, decimal point removed"}}},
              {"test", {{"$ref", "#/$defs/entry"}}},
              {"axes",
               {{"type", "object"},
                {"minProperties", 1},
                {"additionalProperties", {{"type", "array"}, {"minItems", 1}}}}}}}}}}}}}};
  return schema;
}

}  // namespace shearlab::runner

namespace shearlab::runner {

namespace {
// Concatenation by appending: GCC 12's -Wrestrict misfires on `"text" + std::string`.
std::string cat(std::initializer_list<std::string_view> parts) {
  std::string s;
  for (auto p : parts) s.append(p);
  return s;
}
}  // namespace

std::string spec_fields_markdown() {
  auto type_name = [](const SpecField& f) -> std::string {
    switch (f.type) {
      case FieldType::number:
        return "number";
      case FieldType::integer:
        return "integer";
      case FieldType::string:
        return "string";
      case FieldType::choice: {
        std::string s;
        for (const auto& c : f.choices) s += cat({s.empty() ? "" : " \\| ", "`", c, "`"});
        return s;
      }
      case FieldType::number_array:
        return "array of numbers";
      case FieldType::integer_array:
        return "array of integers";
      case FieldType::number_or_null:
        return "number or null";
      case FieldType::number_or_choice:
        return cat({"number or `", f.choices.front(), "`"});
    }
    return "";
  };
  std::string out =
      "| field | type | unit | range | default | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& f : test_spec_fields()) {
    std::string def =
        f.required ? std::string("required")
                   : (f.has_default ? cat({"`", f.default_value.dump(), "`"}) : std::string());
    if (f.when) {
      std::string vals;
      for (const auto& v : f.when->values) vals += cat({vals.empty() ? "" : ", ", v});
      def += cat({" (when ", f.when->path, " = ", vals, ")"});
    }
    const std::string range = f.range.unbounded() ? std::string() : f.range.text();
    out += cat({"| `", f.path, "` | ", type_name(f), " | ", f.unit, " | ", range, " | ", def, " | ",
                f.doc, " |\n"});
  }
  return out;
}

}  // namespace shearlab::runner
