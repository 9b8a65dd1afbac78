#pragma once
// The 16 sieving sets of tests/fixtures/sieve with their published regions, ordered by size
// (the lower window first: E5 0.22 kg/m³ prints its columns swapped), and the automatic regions
// of a set under given criteria.
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "engine/analysis/regions.h"
#include "engine/analysis/sieve.h"
#include "tests/analysis/fixtures.h"

namespace brisance::analysis::testing {

struct PublishedRegion {
  std::pair<double, double> window_mm;
  double slope_reproduced = 0, slope_paper = 0;
};

struct DevSet {
  std::string id;
  NsData data;
  PublishedRegion lower, upper;  ///< the fine and the intermediate region by position
};

inline std::vector<DevSet> load_dev_sets() {
  std::vector<DevSet> sets;
  const auto rows = read_table(fixture_dir() + "/expected_regressions.csv");
  for (std::size_t i = 0; i + 1 < rows.size(); i += 2) {
    DevSet s;
    s.id = rows[i].at("id");
    s.data = sieve_to_ns(parse_sieve_csv(read_file(fixture_dir() + "/" + s.id + ".csv")),
                         x_min_override(s.id));
    PublishedRegion r[2];
    for (int k = 0; k < 2; ++k) {
      const auto& row = rows[i + k];
      r[k].window_mm = {std::stod(row.at("window_lo_mm")), std::stod(row.at("window_hi_mm"))};
      r[k].slope_reproduced = std::stod(row.at("alpha_reproduced"));
      r[k].slope_paper = std::stod(row.at("alpha_paper"));
    }
    if (r[0].window_mm.first > r[1].window_mm.first) std::swap(r[0], r[1]);
    s.lower = r[0];
    s.upper = r[1];
    sets.push_back(s);
  }
  return sets;
}

/// Automatic regions of `data` with `criteria` (regions.h), both windows searched.
inline RegionAnalysis auto_regions(const NsData& data, const DetectOptions& criteria) {
  RegionOptions o;
  o.detect = criteria;
  return analyze_regions(data, o);
}

/// Regions (0, 1 or 2) whose automatic slope lies within `tol` of the reproduced published one.
inline int hits(const DevSet& s, const RegionAnalysis& ra, double tol = 0.05) {
  int h = 0;
  if (ra.fine.ok && std::abs(ra.fine.line.slope - s.lower.slope_reproduced) < tol) ++h;
  if (ra.intermediate.ok && std::abs(ra.intermediate.line.slope - s.upper.slope_reproduced) < tol)
    ++h;
  return h;
}

}  // namespace brisance::analysis::testing
