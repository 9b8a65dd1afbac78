#include "engine/io/table_csv.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include "engine/common/error.h"

namespace brisance {

namespace {

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    out.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

NumericTable read_numeric_csv(const std::string& text, const std::string& file) {
  NumericTable t;
  std::istringstream in(text);
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const auto cells = fields(line);
    if (t.names.empty()) {
      t.names = cells;
      for (const auto& n : t.names) t.columns[n];
      continue;
    }
    if (cells.size() != t.names.size())
      throw InputError(file, "line " + std::to_string(number) + ": " + std::to_string(cells.size()) +
                                 " fields, the header has " + std::to_string(t.names.size()));
    for (std::size_t k = 0; k < cells.size(); ++k) {
      double v = NAN;
      const auto [end, ec] = std::from_chars(cells[k].data(), cells[k].data() + cells[k].size(), v);
      if (ec != std::errc() || end != cells[k].data() + cells[k].size()) v = NAN;
      t.columns[t.names[k]].push_back(v);
    }
  }
  return t;
}

}  // namespace brisance
