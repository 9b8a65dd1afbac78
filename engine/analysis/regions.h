#pragma once
// Region regressions of Paper IV Tables II–III: ln n = ln C + slope · ln s on the fine and the
// intermediate region, and the Napier-Munn comparison of the two lines.
//
// Windows given by the user (bin edges in mm) are used as they are. Missing windows are found:
// - sieve data, both missing: the thesis's criteria (region_detect.h): per-region regressions
//   grown from every candidate break while the next point stays inside the line's prediction
//   interval, Napier-Munn offset/gradient tests between them, Table E limits of the fine region;
// - one window given: the other region grows from the first point past it (the same
//   prediction-interval rule); the comparison is reported as for given windows;
// - fragment lists and n(s) input, both missing: a segmented regression in log–log space (an
//   optional head of 2–3 points flatter than slope −1, fine, intermediate, an optional boulder
//   tail; each segment its own line; minimum BIC = N ln(SSE/N) + (3 per segment − 1) ln N) with a
//   Chow F-test of the fine/intermediate break (warning when p ≥ 0.05). Simulated fragment
//   counts have their break near s_f ≈ 10 particles, not at a sieve size, so Table E does not
//   apply to them.
// regions = 1 fits the longest straight range as the only (fine) region; regions = 3 adds the
// boulders: the points above the intermediate region, fitted with their own line.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/analysis/linreg.h"
#include "engine/analysis/napier_munn.h"
#include "engine/analysis/region_detect.h"
#include "engine/analysis/ns_data.h"

namespace brisance::analysis {

struct Region {
  bool ok = false;
  bool skipped = false;                 ///< not asked for (regions = 1, or no boulders asked)
  std::string reason;                   ///< why not ok
  LineFit line;                         ///< x = ln s, y = ln n
  std::vector<std::size_t> points;      ///< indices into NsData::points
  std::pair<double, double> window{0, 0};  ///< bin edges actually covered (mm, or s for n_s)
  std::pair<double, double> s_range{0, 0};  ///< s of the first and last point
};

struct RegionOptions {
  /// Windows as bin edges (mm for sieve data and fragments, s for n(s) input).
  std::optional<std::pair<double, double>> fine, inter;
  int regions = 2;         ///< 1 (one power law), 2 (fine, intermediate), 3 (+ boulders)
  DetectOptions detect;    ///< criteria of the automatic search (Table E for sieve data only)
};

struct RegionAnalysis {
  /// "given" | "auto" | "given_fine" (intermediate searched) | "given_intermediate"
  std::string method;
  int regions = 2;
  Region fine, intermediate, boulders;
  Comparison comparison;
  std::optional<double> break_F, break_p;  ///< the test behind the automatic break
  std::size_t excluded_head = 0, excluded_tail = 0;  ///< points left out (auto)
  /// "thesis_criteria" | "segmented_bic" | "prediction_interval_growth" |
  /// "longest_straight_range"; empty when both windows were given.
  std::string detector;
  std::optional<Detection> detection;     ///< the candidates (thesis criteria)
  std::string fine_stop, inter_stop;      ///< why a searched region ends where it does
  DetectOptions criteria;
  std::vector<std::string> warnings;
};

/// Points whose whole bin [x_lo_mm, x_hi_mm] lies inside [lo, hi] (relative tolerance 1e-9).
std::vector<std::size_t> points_in_window(const NsData& data, double lo, double hi);

Region fit_region(const NsData& data, std::vector<std::size_t> idx);
Comparison compare_regions(const NsData& data, const Region& a, const Region& b);

/// Throws InputError for regions outside 1–3, --inter with regions = 1, a malformed window,
/// or a window that uses a bin next to a non-monotone sieve row (naming the row).
RegionAnalysis analyze_regions(const NsData& data, const RegionOptions& options);

/// The `regions` object; `data` is the n(s) the analysis was made on (for candidate windows).
nlohmann::json to_json(const NsData& data, const RegionAnalysis& r);

}  // namespace brisance::analysis
