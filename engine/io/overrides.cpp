#include "engine/io/overrides.h"

#include <algorithm>
#include <vector>

#include "engine/common/error.h"
#include "engine/io/job_schema.h"

namespace brisance {
namespace {

bool is_index(const std::string& s) {
  return !s.empty() && s.size() < 10 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string joined(const std::vector<std::string>& segments, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += (i ? "." : "") + segments[i];
  return out;
}

std::string pointer_of(const std::vector<std::string>& segments, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) {
    out += "/";
    for (char c : segments[i]) out += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
  }
  return out;
}

const char* kind_of(const nlohmann::json& v) {
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number()) return "a number";
  return "a value";
}

}  // namespace

void apply_override(nlohmann::json& job, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set", "\"" + assignment +
                                  "\" is not key.path=value (example: --set scene.particle_diameter_mm=0.05)");
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);

  std::vector<std::string> segments;
  std::size_t start = 0;
  while (true) {
    std::size_t dot = key.find('.', start);
    segments.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (std::any_of(segments.begin(), segments.end(), [](const std::string& s) { return s.empty(); }))
    throw InputError("--set", "\"" + key + "\" has an empty path segment; write fields as scene.size_mm.0");

  nlohmann::json value = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) value = text;

  nlohmann::json* node = &job;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string& seg = segments[i];
    if (node->is_null()) {
      // An absent array addressed by index starts as its schema default, so
      // scene.size_mm.0=2 changes one edge and keeps the others.
      const nlohmann::json* s = job_subschema(pointer_of(segments, i));
      if (is_index(seg) && s && s->contains("default") && (*s)["default"].is_array())
        *node = (*s)["default"];
      else
        *node = nlohmann::json::object();
    }
    const bool last = i + 1 == segments.size();
    if (node->is_object()) {
      node = &(*node)[seg];
    } else if (node->is_array()) {
      if (!is_index(seg) || std::stoul(seg) >= node->size())
        throw InputError("--set", "\"" + key + "\": " + joined(segments, i) + " is an array of " +
                                      std::to_string(node->size()) + " items; index it with 0.." +
                                      std::to_string(node->size() == 0 ? 0 : node->size() - 1));
      node = &(*node)[std::stoul(seg)];
    } else {
      throw InputError("--set", "\"" + key + "\": " + joined(segments, i) + " is " + kind_of(*node) +
                                    ", not an object, so it has no field \"" + seg + "\"");
    }
    if (last) *node = value;
  }
}

}  // namespace brisance
