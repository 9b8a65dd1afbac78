#pragma once
// The thesis's own regressions of n(s), reported beside the law fits because its figures were
// made with them:
// - Paper IV Table IV: the fines fitted with ln n = ln C1 − α ln s − s/s_f (linear in ln C1,
//   α and 1/s_f), unweighted as printed in the table, and with the weights 1/√(ln s) the text
//   tried next ("then the average value of −α for p0 ≥ −0.05 becomes −1.688").
// - Paper II Fig. 4(c): the grinding exponent β as the straight-line slope of ln n against
//   ln s for 1 ≤ s ≤ 100 ("n(s) follows the crushing power law n(s) ∝ s^−2.9 for fragments of
//   a size up to about s ~ 100").
// Exponents are reported positive (n ∝ s^−α), as everywhere in the analysis.
#include <cstddef>
#include <string>
#include <vector>

#include "engine/analysis/ns_data.h"

namespace brisance::analysis {

enum class FinesWeighting {
  unweighted,     ///< Table IV as printed
  inv_sqrt_ln_s,  ///< weights 1/√(ln s); s = 1 (infinite weight) is then fitted exactly
};
const char* to_string(FinesWeighting w);

struct FinesRegression {
  FinesWeighting weighting = FinesWeighting::unweighted;
  bool ok = false;
  std::string reason;  ///< why not ok
  double lnC1 = 0, lnC1_err = 0;
  double alpha = 0, alpha_err = 0;
  /// Cut-off s_f = 1/b of the fitted −b·s term. A fit asking for b < 0 (a rising tail) is
  /// refitted without the term: s_f = ∞ (Table IV's 2.62E30 at p0 = −0.2), `cutoff` false.
  bool cutoff = true;
  double s_f = 0, s_f_err = 0;
  double adj_r2 = 0;
  double s_lo = 0, s_hi = 0;  ///< the s range of the points used
  std::size_t n_points = 0;
  std::vector<std::string> warnings;
};

/// Fits the points of `d` with s_min ≤ s ≤ s_max and n > 0.
/// With `inv_sqrt_ln_s`, points below s = 1 are left out (their weight is undefined) and a point
/// at s = 1 is the limit of an infinite weight: the fit passes through it (an equality
/// constraint), the other points carry 1/√(ln s).
FinesRegression fines_regression(const NsData& d, FinesWeighting weighting, double s_min,
                                 double s_max);

struct CrushingSlope {
  bool ok = false;
  std::string reason;
  double beta = 0, beta_err = 0;  ///< −slope and its standard error
  double lnC = 0;
  double r2 = 0;
  double s_lo = 0, s_hi = 0;
  std::size_t n_points = 0;
};

/// Ordinary least squares of ln n on ln s over the points with s_min ≤ s ≤ s_max and n > 0
/// (Paper II: 1 ≤ s ≤ 100).
CrushingSlope crushing_slope(const NsData& d, double s_min = 1, double s_max = 100);

}  // namespace brisance::analysis
