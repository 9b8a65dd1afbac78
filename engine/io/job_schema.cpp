#include "engine/io/job_schema.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <sstream>

// GCC 12 reports a false -Wrestrict inside valijson's JSON-pointer string building (GCC bug
// 105329); it is not ours to fix, so it is silenced for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "engine/common/error.h"
#include "engine/io/embedded_schemas.h"

namespace brisance {
namespace {

using nlohmann::json;

/// A parsed schema document and its compiled valijson form; built once, read-only afterwards
/// (valijson validation does not modify the schema, so concurrent validations are safe).
class CompiledSchema {
 public:
  explicit CompiledSchema(const char* text) : doc_(json::parse(text)) {
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    valijson::adapters::NlohmannJsonAdapter adapter(doc_);
    parser.populateSchema(adapter, schema_);
  }
  const json& doc() const { return doc_; }

  std::vector<valijson::ValidationResults::Error> validate(const json& value) const {
    valijson::Validator validator(valijson::Validator::kStrongTypes);
    valijson::ValidationResults results;
    valijson::adapters::NlohmannJsonAdapter target(value);
    std::vector<valijson::ValidationResults::Error> errors;
    if (validator.validate(schema_, target, &results)) return errors;
    valijson::ValidationResults::Error e;
    while (results.popError(e)) errors.push_back(e);
    return errors;
  }

 private:
  json doc_;
  valijson::Schema schema_;
};

const CompiledSchema& job_compiled() {
  static const CompiledSchema s(embedded::job_schema_json);
  return s;
}

const CompiledSchema& result_compiled() {
  static const CompiledSchema s(embedded::result_schema_json);
  return s;
}

std::string escape_token(const std::string& token) {
  std::string out;
  for (char c : token) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

/// valijson names the path as {"<root>", "[scene]", "[size_mm]", "[0]"}.
std::vector<std::string> context_tokens(const std::vector<std::string>& context) {
  std::vector<std::string> tokens;
  for (const auto& c : context) {
    if (c == "<root>") continue;
    if (c.size() >= 2 && c.front() == '[' && c.back() == ']')
      tokens.push_back(c.substr(1, c.size() - 2));
    else
      tokens.push_back(c);
  }
  return tokens;
}

std::string to_pointer(const std::vector<std::string>& tokens) {
  std::string p;
  for (const auto& t : tokens) {
    p += '/';
    p += escape_token(t);
  }
  return p;
}

/// Human name of a field: scene.size_mm[0].
std::string dotted(const std::vector<std::string>& tokens, const json& root) {
  std::string name;
  const json* node = &root;
  for (const auto& t : tokens) {
    if (node && node->is_array()) {
      name += "[" + t + "]";
      std::size_t i = std::stoul(t);
      node = i < node->size() ? &(*node)[i] : nullptr;
    } else {
      if (!name.empty()) name += ".";
      name += t;
      node = (node && node->is_object() && node->contains(t)) ? &(*node)[t] : nullptr;
    }
  }
  return name.empty() ? "the job" : name;
}

const json* value_at(const json& root, const std::vector<std::string>& tokens) {
  const json* node = &root;
  for (const auto& t : tokens) {
    if (node->is_object()) {
      auto it = node->find(t);
      if (it == node->end()) return nullptr;
      node = &*it;
    } else if (node->is_array()) {
      char* end = nullptr;
      unsigned long i = std::strtoul(t.c_str(), &end, 10);
      if (t.empty() || *end != '\0' || i >= node->size()) return nullptr;
      node = &(*node)[i];
    } else {
      return nullptr;
    }
  }
  return node;
}

const json* subschema_at(const json& schema, const std::vector<std::string>& tokens) {
  const json* s = &schema;
  for (const auto& t : tokens) {
    if (s->contains("properties") && (*s)["properties"].contains(t)) {
      s = &(*s)["properties"][t];
    } else if (s->contains("items") && !t.empty() &&
               std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      s = &(*s)["items"];
    } else {
      return nullptr;
    }
  }
  return s;
}

/// Unit implied by a field name's suffix, for messages.
std::string unit_of(const std::vector<std::string>& tokens) {
  std::string field;
  for (auto it = tokens.rbegin(); it != tokens.rend(); ++it) {
    if (!it->empty() && !std::all_of(it->begin(), it->end(), [](unsigned char c) { return std::isdigit(c); })) {
      field = *it;
      break;
    }
  }
  static const std::pair<const char*, const char*> suffixes[] = {
      {"_per_us", "1/µs"}, {"_per_s", "1/s"}, {"_kg_m3", "kg/m³"}, {"_mm", "mm"}, {"_us", "µs"},
      {"_GPa", "GPa"},     {"_MPa", "MPa"},   {"_J", "J"},         {"_s", "s"}};
  for (const auto& [suffix, unit] : suffixes) {
    std::string s(suffix);
    if (field.size() > s.size() && field.compare(field.size() - s.size(), s.size(), s) == 0)
      return unit;
  }
  return {};
}

std::string format_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string range_text(const json& s) {
  // When a field has both an exclusive and an inclusive bound on one side, the stricter one
  // is the rule to state.
  auto stricter = [&](const char* exclusive, const char* inclusive, bool lower) {
    if (!s.contains(exclusive)) return false;
    if (!s.contains(inclusive)) return true;
    const double e = s[exclusive].get<double>(), i = s[inclusive].get<double>();
    return lower ? e >= i : e <= i;
  };
  std::vector<std::string> parts;
  if (stricter("exclusiveMinimum", "minimum", true))
    parts.push_back("> " + format_number(s["exclusiveMinimum"].get<double>()));
  else if (s.contains("minimum"))
    parts.push_back(">= " + format_number(s["minimum"].get<double>()));
  if (stricter("exclusiveMaximum", "maximum", false))
    parts.push_back("< " + format_number(s["exclusiveMaximum"].get<double>()));
  else if (s.contains("maximum"))
    parts.push_back("<= " + format_number(s["maximum"].get<double>()));
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? " and " : "") + parts[i];
  return out;
}

std::string type_text(const json& s) {
  if (!s.contains("type")) return "a value";
  const json& t = s["type"];
  auto one = [](const std::string& name) -> std::string {
    if (name == "integer") return "an integer";
    if (name == "array") return "an array";
    if (name == "object") return "an object";
    if (name == "null") return "null";
    return "a " + name;
  };
  if (t.is_string()) return one(t.get<std::string>());
  std::string out;
  for (std::size_t i = 0; i < t.size(); ++i) out += (i ? " or " : "") + one(t[i]);
  return out;
}

std::string enum_text(const json& values) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + values[i].dump();
  return out;
}

/// "numbers", "integers": the item type of an array, for "an array of 3 numbers".
std::string plural_type(const json& items) {
  std::string t = items.value("type", json("value")).is_string() ? items.value("type", "value") : "value";
  return t + "s";
}

/// "a number > 0 and <= 1000 (mm)", "one of \"box\", \"cylinder\"", "an array of 3 numbers ...".
std::string allowed_text(const json& s, const std::string& unit) {
  if (s.contains("enum")) return "one of " + enum_text(s["enum"]);
  std::string out = type_text(s);
  if (s.value("type", json()) == "array" && s.contains("items")) {
    const json& items = s["items"];
    std::string count;
    if (s.contains("minItems") && s.contains("maxItems") && s["minItems"] == s["maxItems"])
      count = std::to_string(s["minItems"].get<int>()) + " ";
    out = "an array of " + count + plural_type(items);
    std::string r = range_text(items);
    if (!r.empty()) out += ", each " + r;
  } else {
    std::string r = range_text(s);
    if (!r.empty()) out += " " + r;
  }
  if (!unit.empty()) out += " (" + unit + ")";
  return out;
}

bool type_matches(const json& v, const std::string& type) {
  if (type == "number") return v.is_number();
  if (type == "integer") return v.is_number_integer();
  if (type == "string") return v.is_string();
  if (type == "boolean") return v.is_boolean();
  if (type == "array") return v.is_array();
  if (type == "object") return v.is_object();
  if (type == "null") return v.is_null();
  return true;
}

bool type_ok(const json& v, const json& s) {
  if (!s.contains("type")) return true;
  const json& t = s["type"];
  if (t.is_string()) return type_matches(v, t.get<std::string>());
  return std::any_of(t.begin(), t.end(), [&](const json& x) { return type_matches(v, x); });
}

bool range_ok(double x, const json& s) {
  if (s.contains("exclusiveMinimum") && !(x > s["exclusiveMinimum"].get<double>())) return false;
  if (s.contains("minimum") && !(x >= s["minimum"].get<double>())) return false;
  if (s.contains("exclusiveMaximum") && !(x < s["exclusiveMaximum"].get<double>())) return false;
  if (s.contains("maximum") && !(x <= s["maximum"].get<double>())) return false;
  return true;
}

std::string value_text(const json& v) {
  std::string d = v.dump();
  if (d.size() > 60) d = d.substr(0, 57) + "...";
  if (v.is_string()) return "the string " + d;
  if (v.is_array()) return "the array " + d;
  if (v.is_object()) return "an object";
  return d;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// The job has a key its object's schema does not list.
[[noreturn]] void throw_unknown_field(const json& job, const std::vector<std::string>& tokens,
                                      const json& object, const json& object_schema) {
  const json& props = object_schema.contains("properties") ? object_schema["properties"] : json();
  std::string unknown;
  for (auto it = object.begin(); it != object.end(); ++it) {
    if (!props.contains(it.key())) {
      unknown = it.key();
      break;
    }
  }
  std::vector<std::string> key_tokens = tokens;
  key_tokens.push_back(unknown);
  std::string where = tokens.empty() ? "at the top level" : "in " + dotted(tokens, job);
  std::string msg = "unknown field \"" + unknown + "\" " + where;
  std::string best;
  std::size_t best_d = 1000;
  std::string allowed;
  for (auto it = props.begin(); it != props.end(); ++it) {
    allowed += (allowed.empty() ? "" : ", ") + it.key();
    std::size_t d = edit_distance(unknown, it.key());
    if (d < best_d) best_d = d, best = it.key();
  }
  if (!best.empty() && best_d <= std::max<std::size_t>(2, unknown.size() / 3))
    msg += " (did you mean \"" + best + "\"?)";
  msg += "; allowed fields: " + allowed;
  throw InputError(to_pointer(key_tokens), msg);
}

/// Turns valijson's first, most specific error into a message naming field, value and rule.
[[noreturn]] void throw_job_error(const json& job,
                                  const std::vector<valijson::ValidationResults::Error>& errors) {
  // valijson reports the innermost failure before the enclosing ones; the deepest context is
  // the field to blame.
  const valijson::ValidationResults::Error* pick = &errors.front();
  for (const auto& e : errors)
    if (e.context.size() > pick->context.size()) pick = &e;
  std::vector<std::string> tokens = context_tokens(pick->context);
  const std::string pointer = to_pointer(tokens);
  const json* value = value_at(job, tokens);
  const json* schema = subschema_at(job_compiled().doc(), tokens);
  const std::string name = dotted(tokens, job);
  if (!value || !schema) throw InputError(pointer.empty() ? "/" : pointer, pick->description);

  if (!type_ok(*value, *schema)) {
    throw InputError(pointer.empty() ? "/" : pointer,
                     name + " must be " + allowed_text(*schema, unit_of(tokens)) + ", got " +
                         value_text(*value));
  }
  if (value->is_object() && schema->value("additionalProperties", json(true)) == json(false)) {
    const json& props = schema->contains("properties") ? (*schema)["properties"] : json::object();
    for (auto it = value->begin(); it != value->end(); ++it)
      if (!props.contains(it.key())) throw_unknown_field(job, tokens, *value, *schema);
  }
  if (schema->contains("enum")) {
    const json& e = (*schema)["enum"];
    if (std::find(e.begin(), e.end(), *value) == e.end())
      throw InputError(pointer, name + " = " + value->dump() + " is not allowed; allowed values: " +
                                    enum_text(e));
  }
  if (value->is_number() && !range_ok(value->get<double>(), *schema)) {
    throw InputError(pointer, name + " = " + value->dump() + " is out of range; allowed: " +
                                  allowed_text(*schema, unit_of(tokens)));
  }
  if (value->is_string() && schema->contains("maxLength")) {
    // Characters as JSON Schema counts them: code points, not bytes.
    std::size_t n = 0;
    for (unsigned char c : value->get_ref<const std::string&>()) n += (c & 0xc0) != 0x80;
    const auto limit = (*schema)["maxLength"].get<std::size_t>();
    if (n > limit)
      throw InputError(pointer, name + " is " + std::to_string(n) + " characters long (" +
                                    value_text(*value) + "); allowed: at most " +
                                    std::to_string(limit) + " characters");
  }
  if (value->is_array()) {
    std::size_t n = value->size();
    bool too_few = schema->contains("minItems") && n < (*schema)["minItems"].get<std::size_t>();
    bool too_many = schema->contains("maxItems") && n > (*schema)["maxItems"].get<std::size_t>();
    if (too_few || too_many)
      throw InputError(pointer, name + " has " + std::to_string(n) + " item" + (n == 1 ? "" : "s") +
                                    "; it must be " + allowed_text(*schema, unit_of(tokens)));
  }
  throw InputError(pointer.empty() ? "/" : pointer, name + ": " + pick->description);
}

/// Inserts schema defaults for absent fields (recursing into inserted objects) and stores
/// "number" fields as doubles.
void fill_defaults(json& node, const json& schema) {
  const json type = schema.value("type", json());
  if (type == "number" && node.is_number()) {
    node = node.get<double>();
    return;
  }
  if (node.is_array() && schema.contains("items")) {
    for (auto& item : node) fill_defaults(item, schema["items"]);
    return;
  }
  if (!node.is_object() || !schema.contains("properties")) return;
  for (auto it = schema["properties"].begin(); it != schema["properties"].end(); ++it) {
    if (!node.contains(it.key())) {
      if (!it->contains("default")) continue;
      node[it.key()] = (*it)["default"];
    }
    fill_defaults(node[it.key()], *it);
  }
}

void check_window(const json& job, const char* field) {
  const json& analysis = job["analysis"];
  if (!analysis.contains(field)) return;
  double lo = analysis[field][0].get<double>();
  double hi = analysis[field][1].get<double>();
  if (!(lo < hi))
    throw InputError(std::string("/analysis/") + field,
                     std::string("analysis.") + field + " = " + analysis[field].dump() +
                         " is not a window: it must be [lo, hi] with lo < hi (mm)");
}

/// Rules across fields, which JSON Schema cannot state readably.
void check_cross_fields(const json& job) {
  double dt_safety = job["run"]["dt_safety"].get<double>();
  if (dt_safety > 1 && !job["unsafe"].get<bool>())
    throw InputError("/run/dt_safety",
                     "run.dt_safety = " + format_number(dt_safety) +
                         " is above 1: the time step dt = dt_safety × dt_crit would exceed the "
                         "critical time step dt_crit = 2/ω_max, where the leapfrog diverges; "
                         "allowed: > 0 and <= 1, or up to 10 with \"unsafe\": true");
  check_window(job, "fine_mm");
  check_window(job, "inter_mm");
  if (job["analysis"].value("regions", 2) == 1 && job["analysis"].contains("inter_mm"))
    throw InputError("/analysis/inter_mm",
                     "analysis.inter_mm is given but analysis.regions = 1 fits one region only; "
                     "drop inter_mm or set regions to 2 or 3");
  const json& scene = job["scene"];
  if (scene["kind"] == "cylinder") {
    double hole = scene["hole_diameter_mm"].get<double>();
    double diameter = scene["diameter_mm"].get<double>();
    if (!(hole < diameter))
      throw InputError("/scene/hole_diameter_mm",
                       "scene.hole_diameter_mm = " + format_number(hole) +
                           " must be smaller than scene.diameter_mm = " + format_number(diameter) +
                           " (mm)");
  }
  const std::string load_kind = job["load"]["kind"].get<std::string>();
  const bool has_mantle = scene["kind"] == "cylinder" || scene["kind"] == "disk";
  if (load_kind == "borehole" && !(has_mantle && scene["hole_diameter_mm"].get<double>() > 0))
    throw InputError("/load/kind",
                     "load.kind = \"borehole\" needs a borehole to load: scene.kind = \"cylinder\" "
                     "or \"disk\" with scene.hole_diameter_mm > 0 (mm); got scene.kind = " +
                         scene["kind"].dump() + ", scene.hole_diameter_mm = " +
                         format_number(scene["hole_diameter_mm"].get<double>()));
  if ((load_kind == "inflation" || load_kind == "grinding") && scene["kind"] != "cylinder")
    throw InputError("/load/kind", "load.kind = \"" + load_kind +
                                       "\" acts about the cylinder axis and needs scene.kind = "
                                       "\"cylinder\"; got scene.kind = " + scene["kind"].dump());
  // Refused here rather than in the load factory, so a bad job fails before the packing is built.
  if (load_kind == "crack_pressure" && scene["kind"] != "crack_cube")
    throw InputError("/load/kind", "load.kind = \"crack_pressure\" loads the flanks of the crack "
                                   "cut by scene.kind = \"crack_cube\"; got scene.kind = " +
                                       scene["kind"].dump());
  if (scene["quiet_mantle"].get<bool>() && !has_mantle)
    throw InputError("/scene/quiet_mantle",
                     "scene.quiet_mantle = true needs a mantle: scene.kind = \"cylinder\" or \"disk\"; got "
                     "scene.kind = " + scene["kind"].dump());
}

std::string error_line(const valijson::ValidationResults::Error& e) {
  std::string p = to_pointer(context_tokens(e.context));
  return (p.empty() ? "/" : p) + ": " + e.description;
}

}  // namespace

const nlohmann::json& job_schema() { return job_compiled().doc(); }
const nlohmann::json& result_schema() { return result_compiled().doc(); }

namespace {
std::vector<std::string> pointer_tokens(const std::string& pointer) {
  nlohmann::json::json_pointer p(pointer);  // throws nlohmann's parse_error on a malformed pointer
  std::vector<std::string> tokens;
  while (!p.empty()) {
    tokens.insert(tokens.begin(), p.back());
    p.pop_back();
  }
  return tokens;
}
}  // namespace

const nlohmann::json* job_subschema(const std::string& pointer) {
  return subschema_at(job_schema(), pointer_tokens(pointer));
}

std::string job_field_allowed_text(const std::string& pointer) {
  const std::vector<std::string> tokens = pointer_tokens(pointer);
  const json* s = subschema_at(job_schema(), tokens);
  return s ? allowed_text(*s, unit_of(tokens)) : std::string();
}

nlohmann::json validate_job(const nlohmann::json& job) {
  if (!job.is_object())
    throw InputError("/", "a job must be a JSON object ({...}), got " + value_text(job));
  auto errors = job_compiled().validate(job);
  if (!errors.empty()) throw_job_error(job, errors);
  nlohmann::json filled = job;
  fill_defaults(filled, job_schema());
  // The defaults themselves must satisfy the schema; a failure here is a schema bug.
  errors = job_compiled().validate(filled);
  if (!errors.empty()) throw_job_error(filled, errors);
  check_cross_fields(filled);
  return filled;
}

std::vector<std::string> validate_result(const nlohmann::json& result) {
  std::vector<std::string> lines;
  const auto errors = result_compiled().validate(result);
  // valijson repeats each failure up the tree ("Failed to validate against child schema #0");
  // those add nothing once a specific problem is listed.
  auto aggregate = [](const valijson::ValidationResults::Error& e) {
    return e.description.rfind("Failed to validate", 0) == 0;
  };
  const bool any_specific = std::any_of(errors.begin(), errors.end(), [&](const auto& e) { return !aggregate(e); });
  for (const auto& e : errors) {
    if (any_specific && aggregate(e)) continue;
    std::string line = error_line(e);
    if (std::find(lines.begin(), lines.end(), line) == lines.end()) lines.push_back(line);
  }
  return lines;
}

std::string job_hash(const nlohmann::json& validated_job) {
  // nlohmann::json keeps object keys sorted, so dump() is canonical for a given content.
  const std::string canonical = validated_job.dump();
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : canonical) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace brisance
