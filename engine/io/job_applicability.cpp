#include "engine/io/job_applicability.h"

#include <algorithm>

#include "engine/io/job_schema.h"

namespace brisance {

namespace {

using json = nlohmann::json;

const json& conditions_of(const std::string& pointer) {
  static const json none = json::object();
  const json& schema = job_schema();
  if (!schema.contains("x-applies-when")) return none;
  const json& table = schema["x-applies-when"];
  return table.contains(pointer) ? table[pointer] : none;
}

bool holds(const json& job, const std::string& pointer, const json& condition) {
  const json::json_pointer p(pointer);
  const json value = job.contains(p) ? job.at(p) : json();
  const bool negated = condition.is_object();
  const json& values = negated ? condition.at("not") : condition;
  const bool listed = std::find(values.begin(), values.end(), value) != values.end();
  return negated ? !listed : listed;
}

std::string dotted(const std::string& pointer) {
  std::string out = pointer.substr(pointer.empty() ? 0 : 1);
  for (char& c : out)
    if (c == '/') c = '.';
  return out;
}

std::string values_text(const json& values) {
  std::string out;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (k > 0) out += k + 1 == values.size() ? " or " : ", ";
    out += values[k].is_string() ? (values[k].get<std::string>().empty() ? "\"\"" : values[k].get<std::string>())
                                 : values[k].dump();
  }
  return out;
}

void drop_inapplicable(const json& job, json& node, const std::string& pointer) {
  if (!node.is_object()) return;
  for (auto it = node.begin(); it != node.end();) {
    const std::string child = pointer + "/" + it.key();
    if (!field_applies(job, child)) {
      it = node.erase(it);
      continue;
    }
    drop_inapplicable(job, *it, child);
    ++it;
  }
}

}  // namespace

bool field_applies(const json& job, const std::string& pointer) {
  const json& conditions = conditions_of(pointer);
  for (auto it = conditions.begin(); it != conditions.end(); ++it)
    if (!holds(job, it.key(), *it)) return false;
  return true;
}

json applicable_job(const json& validated_job) {
  json out = validated_job;
  drop_inapplicable(validated_job, out, "");
  return out;
}

std::string applies_when_text(const std::string& pointer) {
  const json& conditions = conditions_of(pointer);
  std::string out;
  for (auto it = conditions.begin(); it != conditions.end(); ++it) {
    if (!out.empty()) out += " and ";
    const bool negated = it->is_object();
    out += dotted(it.key()) + (negated ? " is not " : " is ") + values_text(negated ? it->at("not") : *it);
  }
  return out;
}

}  // namespace brisance
