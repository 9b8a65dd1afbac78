#include "engine/analysis/napier_munn.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <boost/math/distributions/fisher_f.hpp>

namespace brisance::analysis {

void LineSums::add(double x, double y) {
  n += 1;
  sx += x;
  sy += y;
  sxx += x * x;
  sxy += x * y;
  syy += y * y;
}

LineSums LineSums::operator-(const LineSums& o) const {
  return {n - o.n, sx - o.sx, sy - o.sy, sxx - o.sxx, sxy - o.sxy, syy - o.syy};
}

LineSums LineSums::operator+(const LineSums& o) const {
  return {n + o.n, sx + o.sx, sy + o.sy, sxx + o.sxx, sxy + o.sxy, syy + o.syy};
}

double LineSums::Sxx() const { return n > 0 ? sxx - sx * sx / n : 0; }
double LineSums::Sxy() const { return n > 0 ? sxy - sx * sy / n : 0; }
double LineSums::Syy() const { return n > 0 ? syy - sy * sy / n : 0; }
double LineSums::slope() const { return Sxx() > 0 ? Sxy() / Sxx() : 0; }
double LineSums::intercept() const { return n > 0 ? (sy - slope() * sx) / n : 0; }

double LineSums::sse() const {
  const double s = Sxx();
  if (!(s > 0)) return std::max(0.0, Syy());
  return std::max(0.0, Syy() - Sxy() * Sxy() / s);
}

double f_upper_p(double F, double d1, double d2) {
  if (!(std::isfinite(F) && F >= 0 && d1 > 0 && d2 > 0))
    return std::numeric_limits<double>::quiet_NaN();
  boost::math::fisher_f dist(d1, d2);
  return boost::math::cdf(boost::math::complement(dist, F));
}

Comparison napier_munn(const LineSums& a, const LineSums& b) {
  Comparison c;
  if (a.n < 3 || b.n < 3 || !(a.Sxx() > 0) || !(b.Sxx() > 0)) {
    c.reason = "both regions need ≥ 3 points of different size";
    return c;
  }
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double sse1 = a.sse(), sse2 = b.sse();
  const double v1 = sse1 / (a.n - 2), v2 = sse2 / (b.n - 2);
  const bool first_larger = v1 >= v2;
  const double v_big = first_larger ? v1 : v2, v_small = first_larger ? v2 : v1;
  c.df_resvar_num = static_cast<int>((first_larger ? a.n : b.n) - 2);
  c.df_resvar_den = static_cast<int>((first_larger ? b.n : a.n) - 2);
  c.F_resvar = v_small > 0 ? v_big / v_small : inf;
  c.p_resvar = f_upper_p(c.F_resvar, c.df_resvar_num, c.df_resvar_den);
  c.df_grad = static_cast<int>(a.n + b.n - 4);
  const double sp2 = (sse1 + sse2) / c.df_grad;
  const double db = a.slope() - b.slope();
  c.F_grad = sp2 > 0 ? db * db / (sp2 * (1 / a.Sxx() + 1 / b.Sxx())) : inf;
  c.p_grad = f_upper_p(c.F_grad, 1, c.df_grad);
  // Offset: two parallel lines (common slope) against one line through both regions.
  c.df_int = static_cast<int>(a.n + b.n - 3);
  const double Sxx_w = a.Sxx() + b.Sxx(), Sxy_w = a.Sxy() + b.Sxy();
  const double slope_common = Sxy_w / Sxx_w;
  const double sse_par = std::max(0.0, a.Syy() + b.Syy() - Sxy_w * Sxy_w / Sxx_w);
  const double sse_one = (a + b).sse();
  c.F_int = sse_par > 0 ? std::max(0.0, (sse_one - sse_par) / (sse_par / c.df_int)) : inf;
  c.p_int = f_upper_p(c.F_int, 1, c.df_int);
  c.offset = (b.sy - slope_common * b.sx) / b.n - (a.sy - slope_common * a.sx) / a.n;
  c.ok = true;
  return c;
}

}  // namespace brisance::analysis
