#pragma once
// A sweep's summary.csv: one row per point, the swept values, then every scalar the point's
// result holds (estimators, fragments, fit, regions, Swebrec, energy, timing, ...), so new
// result fields appear as columns without a change here.
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace brisance {

/// The scalar leaves of a result as (dotted path, value): the objects estimators, fragments,
/// fit, regions and swebrec first, then the others in key order. Arrays, and the echo of the
/// job, provenance, history, vtk and per-replica lists, are left out.
std::vector<std::pair<std::string, nlohmann::json>> result_scalars(const nlohmann::json& result);

struct SummaryRow {
  std::size_t point = 0;
  std::string folder;
  std::vector<std::string> values;  ///< one per axis, as written on the command line
  std::string status;               ///< the result's status, or "pending" / "missing"
  nlohmann::json result;            ///< null when the point has no result yet
};

/// RFC 4180 CSV: point, folder, the axis keys, status, then the union of the rows' scalar
/// columns in the order first seen. Empty cells where a point lacks a field.
std::string summary_csv(const std::vector<std::string>& axis_keys, const std::vector<SummaryRow>& rows);

}  // namespace brisance
