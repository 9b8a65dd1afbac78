#include "engine/analysis/linreg.h"

#include <cmath>

namespace brisance::analysis {

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit f;
  f.n = x.size();
  if (f.n < 2 || y.size() != f.n) return f;
  double sx = 0, sy = 0;
  for (std::size_t i = 0; i < f.n; ++i) {
    sx += x[i];
    sy += y[i];
  }
  f.x_mean = sx / f.n;
  f.y_mean = sy / f.n;
  double sxy = 0, syy = 0;
  for (std::size_t i = 0; i < f.n; ++i) {
    const double dx = x[i] - f.x_mean, dy = y[i] - f.y_mean;
    f.sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  if (!(f.sxx > 0)) return f;
  f.slope = sxy / f.sxx;
  f.intercept = f.y_mean - f.slope * f.x_mean;
  for (std::size_t i = 0; i < f.n; ++i) {
    const double r = y[i] - (f.intercept + f.slope * x[i]);
    f.sse += r * r;
  }
  f.r2 = syy > 0 ? 1 - f.sse / syy : 1;
  if (f.n < 3) return f;
  f.residual_var = f.sse / (f.n - 2);
  f.slope_err = std::sqrt(f.residual_var / f.sxx);
  f.intercept_err = std::sqrt(f.residual_var * (1.0 / f.n + f.x_mean * f.x_mean / f.sxx));
  f.adj_r2 = 1 - (1 - f.r2) * (f.n - 1) / (f.n - 2.0);
  f.ok = true;
  return f;
}

}  // namespace brisance::analysis
