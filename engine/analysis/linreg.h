#pragma once
// Ordinary least squares of a straight line y = a + b x, with the quantities the region
// regressions and the Napier-Munn comparison need.
#include <cstddef>
#include <vector>

namespace brisance::analysis {

struct LineFit {
  std::size_t n = 0;
  double intercept = 0, slope = 0;
  double intercept_err = 0, slope_err = 0;  ///< standard errors (need n ≥ 3)
  double sse = 0;       ///< residual sum of squares
  double sxx = 0;       ///< Σ (x - x̄)²
  double x_mean = 0, y_mean = 0;
  double r2 = 0, adj_r2 = 0;
  double residual_var = 0;  ///< sse / (n - 2)
  bool ok = false;          ///< n ≥ 3 and x not constant
};

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace brisance::analysis
