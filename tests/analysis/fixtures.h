#pragma once
// Reading the sieve fixtures (copies of /work/shared/data/sieve in tests/fixtures/sieve).
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "engine/analysis/regions.h"
#include "engine/analysis/sieve.h"

namespace brisance::analysis::testing {

inline std::string fixture_dir() { return std::string(BRISANCE_SOURCE_DIR) + "/tests/fixtures/sieve"; }

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// CSV with a header and double-quoted fields (which may hold commas) → rows of name → value.
inline std::vector<std::map<std::string, std::string>> read_table(const std::string& path) {
  std::vector<std::map<std::string, std::string>> rows;
  std::istringstream in(read_file(path));
  std::string line;
  std::vector<std::string> header;
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::string cur;
    bool q = false;
    for (char c : l) {
      if (c == '"') q = !q;
      else if (c == ',' && !q) {
        f.push_back(cur);
        cur.clear();
      } else if (c != '\r') cur += c;
    }
    f.push_back(cur);
    return f;
  };
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    auto f = split(line);
    if (header.empty()) {
      header = f;
      continue;
    }
    std::map<std::string, std::string> r;
    for (std::size_t i = 0; i < header.size() && i < f.size(); ++i) r[header[i]] = f[i];
    rows.push_back(r);
  }
  return rows;
}

/// "[0.25,45]" → {0.25, 45}
inline std::pair<double, double> parse_bracket(const std::string& s) {
  const auto c = s.find(',');
  return {std::stod(s.substr(1, c - 1)), std::stod(s.substr(c + 1, s.size() - c - 2))};
}

/// x_min override of a data set, from expected_regressions.csv.
inline std::optional<double> x_min_override(const std::string& id) {
  for (const auto& r : read_table(fixture_dir() + "/expected_regressions.csv"))
    if (r.at("id") == id && !r.at("x_min_mm_override").empty())
      return std::stod(r.at("x_min_mm_override"));
  return std::nullopt;
}

/// The straight-line fit of one row of expected_regressions.csv: its data set, with its x_min
/// override, in its window.
inline Region region_of_row(const std::map<std::string, std::string>& row) {
  std::optional<double> x_min;
  if (!row.at("x_min_mm_override").empty()) x_min = std::stod(row.at("x_min_mm_override"));
  const NsData d =
      sieve_to_ns(parse_sieve_csv(read_file(fixture_dir() + "/" + row.at("id") + ".csv")), x_min);
  return fit_region(d, points_in_window(d, std::stod(row.at("window_lo_mm")),
                                        std::stod(row.at("window_hi_mm"))));
}

}  // namespace brisance::analysis::testing
