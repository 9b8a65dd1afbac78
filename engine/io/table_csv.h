#pragma once
// A numeric CSV with a header line (history.csv, a sweep's summary.csv read back): columns by
// name. Lines starting with '#' and blank lines are skipped.
#include <map>
#include <string>
#include <vector>

namespace brisance {

struct NumericTable {
  std::vector<std::string> names;                     ///< in file order
  std::map<std::string, std::vector<double>> columns;  ///< non-numbers read as NaN
  std::size_t rows() const { return columns.empty() ? 0 : columns.begin()->second.size(); }
};

/// Throws InputError(file, "line N: ...") when a row has another number of fields than the
/// header. An empty file gives an empty table.
NumericTable read_numeric_csv(const std::string& text, const std::string& file);

}  // namespace brisance
