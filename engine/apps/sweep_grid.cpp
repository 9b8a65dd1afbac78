#include "engine/apps/sweep_grid.h"

#include <cstdio>
#include <set>

#include "engine/common/error.h"

namespace brisance {

SweepAxis parse_sweep_axis(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set", "\"" + text + "\" is not key.path=v1,v2,... (example: --set material.E_GPa=10,20,40)");
  SweepAxis axis;
  axis.key = text.substr(0, eq);
  const std::string list = text.substr(eq + 1);
  int depth = 0;
  bool quoted = false;
  std::string current;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const char c = list[k];
    if (quoted) {
      if (c == '\\' && k + 1 < list.size()) {
        current += c;
        current += list[++k];
        continue;
      }
      if (c == '"') quoted = false;
    } else if (c == '"') {
      quoted = true;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 0) {
      axis.values.push_back(current);
      current.clear();
      continue;
    }
    current += c;
  }
  axis.values.push_back(current);
  for (const auto& v : axis.values)
    if (v.empty())
      throw InputError("--set", "\"" + text + "\" has an empty value; write the values as key=v1,v2,... without "
                                              "empty entries");
  return axis;
}

std::vector<SweepPoint> sweep_points(const std::vector<SweepAxis>& axes, std::size_t max_points) {
  std::set<std::string> keys;
  double count = 1;
  for (const auto& a : axes) {
    if (!keys.insert(a.key).second)
      throw InputError("--set", a.key + " is given twice; list all its values in one --set " + a.key + "=v1,v2,...");
    count *= static_cast<double>(a.values.size());
  }
  if (count > static_cast<double>(max_points))
    throw InputError("--set", "the grid has " + std::to_string(static_cast<unsigned long long>(count)) +
                                  " points; allowed at most " + std::to_string(max_points));
  std::vector<SweepPoint> points;
  std::vector<std::size_t> at(axes.size(), 0);
  const std::size_t n = static_cast<std::size_t>(count);
  for (std::size_t p = 0; p < n; ++p) {
    SweepPoint point;
    point.index = p + 1;
    for (std::size_t a = 0; a < axes.size(); ++a) point.assignments.push_back(axes[a].key + "=" + axes[a].values[at[a]]);
    char name[32];
    std::snprintf(name, sizeof name, n < 1000 ? "point_%03zu" : "point_%06zu", point.index);
    point.folder = name;
    points.push_back(std::move(point));
    // The last axis varies fastest.
    for (std::size_t a = axes.size(); a-- > 0;) {
      if (++at[a] < axes[a].values.size()) break;
      at[a] = 0;
    }
  }
  return points;
}

nlohmann::json axes_json(const std::vector<SweepAxis>& axes) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& a : axes) out.push_back({{"key", a.key}, {"values", a.values}});
  return out;
}

}  // namespace brisance
