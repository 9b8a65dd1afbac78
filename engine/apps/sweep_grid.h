#pragma once
// The grid of a parameter sweep: `--set key=v1,v2,...` axes, their Cartesian product (the first
// axis varies slowest), and the assignments of each point.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace brisance {

struct SweepAxis {
  std::string key;                   ///< dotted job path, e.g. material.E_GPa
  std::vector<std::string> values;   ///< as written, each one value of `--set key=value`
};

/// Parses one `--set` of a sweep: "key=v1,v2,...". Commas inside [...], {...} or "..." do not
/// split, so `--set scene.size_mm=[2,2,2],[3,3,3]` has two values. Throws InputError("--set", ...)
/// for a missing key, '=' or value, or a key given twice.
SweepAxis parse_sweep_axis(const std::string& text);

struct SweepPoint {
  std::size_t index = 0;                 ///< 1-based
  std::vector<std::string> assignments;  ///< "key=value", one per axis
  std::string folder;                    ///< "point_007"
};

/// Every point of the grid, in order. Throws InputError("--set", ...) for a repeated key or a
/// grid of more than `max_points`.
std::vector<SweepPoint> sweep_points(const std::vector<SweepAxis>& axes, std::size_t max_points = 100000);

/// The axes as the sweep records them ([{"key", "values"}]), to recognise the same sweep again.
nlohmann::json axes_json(const std::vector<SweepAxis>& axes);

}  // namespace brisance
