#include "engine/apps/sweep_summary.h"

#include <algorithm>
#include <map>

namespace brisance {

namespace {

using json = nlohmann::json;

void flatten(const json& node, const std::string& path, std::vector<std::pair<std::string, json>>& out) {
  if (node.is_object()) {
    for (auto it = node.begin(); it != node.end(); ++it) flatten(*it, path + "." + it.key(), out);
  } else if (!node.is_array() && !node.is_null()) {
    out.emplace_back(path, node);
  }
}

std::string cell(const json& v) {
  std::string text;
  if (v.is_string()) text = v.get<std::string>();
  else if (v.is_number_float()) {
    // Shortest text that reads back to the same double.
    text = json(v.get<double>()).dump();
  } else text = v.dump();
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

}  // namespace

std::vector<std::pair<std::string, json>> result_scalars(const json& result) {
  std::vector<std::pair<std::string, json>> out;
  if (!result.is_object()) return out;
  static const char* const first[] = {"estimators", "fragments", "fit", "regions", "swebrec"};
  static const char* const skipped[] = {"job", "provenance", "history", "vtk", "replicas", "status"};
  const auto listed = [](const auto& names, const std::string& key) {
    return std::find_if(std::begin(names), std::end(names), [&](const char* n) { return key == n; }) !=
           std::end(names);
  };
  for (const char* key : first)
    if (result.contains(key)) flatten(result[key], key, out);
  for (auto it = result.begin(); it != result.end(); ++it)
    if (!listed(first, it.key()) && !listed(skipped, it.key())) flatten(*it, it.key(), out);
  return out;
}

std::string summary_csv(const std::vector<std::string>& axis_keys, const std::vector<SummaryRow>& rows) {
  std::vector<std::string> columns;
  std::map<std::string, std::size_t> index;
  std::vector<std::vector<std::pair<std::string, json>>> scalars;
  for (const auto& row : rows) {
    scalars.push_back(result_scalars(row.result));
    for (const auto& [name, value] : scalars.back())
      if (index.emplace(name, columns.size()).second) columns.push_back(name);
  }
  std::string out = "point,folder";
  for (const auto& k : axis_keys) out += "," + cell(json(k));
  out += ",status";
  for (const auto& c : columns) out += "," + cell(json(c));
  out += "\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const SummaryRow& row = rows[r];
    out += std::to_string(row.point) + "," + cell(json(row.folder));
    for (const auto& v : row.values) out += "," + cell(json(v));
    out += "," + cell(json(row.status));
    std::vector<std::string> cells(columns.size());
    for (const auto& [name, value] : scalars[r]) cells[index[name]] = cell(value);
    for (const auto& c : cells) out += "," + c;
    out += "\n";
  }
  return out;
}

}  // namespace brisance
