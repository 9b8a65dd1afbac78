#pragma once
// Region regressions of Paper IV Tables II–III: ln n = ln C + slope · ln s on the fine and the
// intermediate region, and the Napier-Munn comparison of the two lines.
//
// Automatic regions (no windows given), documented for users in the CLI help: a segmented
// regression in log–log space. The points (ascending s) are split into an optional head
// [0,h) (h = 0, 2 or 3, allowed only when its slope is flatter than −1: an under-resolved
// range below the fines, as in the laser-diffraction sets), the fine region [h,k), the intermediate region [k,m) (≥ 3 points each) and an optional
// tail [m,N) (≥ 2 points: the boulders, where n(s) leaves the power law). Every segment gets
// its own straight line; the split with the smallest BIC = N ln(SSE/N) + p ln N (p = 3 per
// segment − 1: two line parameters each plus the breakpoints) wins. The significance of the
// fine/intermediate break is then checked by a Chow F-test of two lines against one on
// [h,m) (p < 0.05); a break that is not significant is still reported, with a warning.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/analysis/linreg.h"
#include "engine/analysis/ns_data.h"

namespace brisance::analysis {

struct Region {
  bool ok = false;
  std::string reason;                   ///< why not ok
  LineFit line;                         ///< x = ln s, y = ln n
  std::vector<std::size_t> points;      ///< indices into NsData::points
  std::pair<double, double> window{0, 0};  ///< bin edges actually covered (mm, or s for n_s)
  std::pair<double, double> s_range{0, 0};  ///< s of the first and last point
};

struct Comparison {
  bool ok = false;
  std::string reason;
  double F_resvar = 0, p_resvar = 0;
  int df_resvar_num = 0, df_resvar_den = 0;
  double F_grad = 0, p_grad = 0;
  int df_grad = 0;
  double F_int = 0, p_int = 0;
  int df_int = 0;
};

struct RegionAnalysis {
  std::string method;  ///< "given" | "auto"
  Region fine, intermediate;
  Comparison comparison;
  std::optional<double> break_F, break_p;  ///< Chow test (auto)
  std::size_t excluded_head = 0, excluded_tail = 0;  ///< points left out (auto)
  std::vector<std::string> warnings;
};

/// Points whose whole bin [x_lo_mm, x_hi_mm] lies inside [lo, hi] (relative tolerance 1e-9).
std::vector<std::size_t> points_in_window(const NsData& data, double lo, double hi);

Region fit_region(const NsData& data, std::vector<std::size_t> idx);
Comparison compare_regions(const NsData& data, const Region& a, const Region& b);

/// Given windows (both or neither; a single one is an InputError), else automatic.
RegionAnalysis analyze_regions(const NsData& data,
                               const std::optional<std::pair<double, double>>& fine,
                               const std::optional<std::pair<double, double>>& inter);

nlohmann::json to_json(const RegionAnalysis& r);

}  // namespace brisance::analysis
