#pragma once
// The Napier-Munn comparison of two straight-line regressions (Paper IV Table III, thesis
// Table D): residual variance, gradient and intercept (offset) F-tests, on running sums so the
// automatic region search can test every candidate window in O(1).
#include <cstddef>
#include <string>

namespace brisance::analysis {

/// Σ1, Σx, Σy, Σx², Σxy, Σy² of a set of points; prefix differences give any contiguous range.
struct LineSums {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  void add(double x, double y);
  LineSums operator-(const LineSums& o) const;
  LineSums operator+(const LineSums& o) const;
  double Sxx() const;
  double Sxy() const;
  double Syy() const;
  double slope() const;      ///< 0 when x is constant
  double intercept() const;
  double sse() const;        ///< residual sum of squares of the least-squares line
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
  /// ln n of the second line minus the first at a common slope (ANCOVA): negative when the
  /// second region lies below the first, the offset to fewer fragments of Paper IV.
  double offset = 0;
};

/// Two regions of ≥ 3 points each with x not constant; otherwise ok = false with a reason.
/// Residual variance: larger over smaller, one-sided; gradient: pooled variance, F(1, n1+n2−4);
/// intercept: common slope against one line through both, F(1, n1+n2−3).
Comparison napier_munn(const LineSums& a, const LineSums& b);

/// Upper tail of the F distribution; NaN for invalid arguments.
double f_upper_p(double F, double d1, double d2);

}  // namespace brisance::analysis
