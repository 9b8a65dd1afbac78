#include "engine/analysis/regions.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <boost/math/distributions/fisher_f.hpp>

#include "engine/analysis/json_util.h"
#include "engine/common/error.h"

namespace brisance::analysis {
namespace {

double f_upper_p(double F, double d1, double d2) {
  if (!(std::isfinite(F) && F >= 0 && d1 > 0 && d2 > 0))
    return std::numeric_limits<double>::quiet_NaN();
  boost::math::fisher_f dist(d1, d2);
  return boost::math::cdf(boost::math::complement(dist, F));
}

struct Sums {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  void add(double x, double y) {
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    syy += y * y;
  }
  double Sxx() const { return sxx - sx * sx / n; }
  double Sxy() const { return sxy - sx * sy / n; }
  double Syy() const { return syy - sy * sy / n; }
  double sse() const {
    const double Sx = Sxx();
    if (!(Sx > 0)) return Syy();
    return std::max(0.0, Syy() - Sxy() * Sxy() / Sx);
  }
};

}  // namespace

std::vector<std::size_t> points_in_window(const NsData& data, double lo, double hi) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    const auto& p = data.points[i];
    if (p.x_lo_mm >= lo * (1 - 1e-9) && p.x_hi_mm <= hi * (1 + 1e-9)) idx.push_back(i);
  }
  return idx;
}

Region fit_region(const NsData& data, std::vector<std::size_t> idx) {
  Region r;
  r.points = std::move(idx);
  std::vector<double> x, y;
  for (auto i : r.points) {
    x.push_back(std::log(data.points[i].s));
    y.push_back(std::log(data.points[i].n));
  }
  if (!r.points.empty()) {
    r.window = {data.points[r.points.front()].x_lo_mm, data.points[r.points.back()].x_hi_mm};
    r.s_range = {data.points[r.points.front()].s, data.points[r.points.back()].s};
  }
  r.line = fit_line(x, y);
  if (r.points.size() < 3) {
    r.reason = "region has " + std::to_string(r.points.size()) + " points; need ≥ 3";
  } else if (!r.line.ok) {
    r.reason = "region points have a single size";
  } else {
    r.ok = true;
  }
  return r;
}

Comparison compare_regions(const NsData& data, const Region& a, const Region& b) {
  Comparison c;
  if (!a.ok || !b.ok) {
    c.reason = "both regions need ≥ 3 points";
    return c;
  }
  const LineFit &f1 = a.line, &f2 = b.line;
  const double n1 = f1.n, n2 = f2.n;
  // Residual variance: larger over smaller, one-sided.
  const bool first_larger = f1.residual_var >= f2.residual_var;
  const double v_big = first_larger ? f1.residual_var : f2.residual_var;
  const double v_small = first_larger ? f2.residual_var : f1.residual_var;
  c.df_resvar_num = static_cast<int>((first_larger ? n1 : n2) - 2);
  c.df_resvar_den = static_cast<int>((first_larger ? n2 : n1) - 2);
  c.F_resvar = v_small > 0 ? v_big / v_small : std::numeric_limits<double>::infinity();
  c.p_resvar = f_upper_p(c.F_resvar, c.df_resvar_num, c.df_resvar_den);
  // Gradient: pooled residual variance.
  c.df_grad = static_cast<int>(n1 + n2 - 4);
  const double sp2 = (f1.sse + f2.sse) / c.df_grad;
  const double db = f1.slope - f2.slope;
  c.F_grad = sp2 > 0 ? db * db / (sp2 * (1 / f1.sxx + 1 / f2.sxx))
                     : std::numeric_limits<double>::infinity();
  c.p_grad = f_upper_p(c.F_grad, 1, c.df_grad);
  // Intercept (offset): ANCOVA with a common slope against one line through both.
  Sums s1, s2, all;
  for (auto i : a.points) {
    const double x = std::log(data.points[i].s), y = std::log(data.points[i].n);
    s1.add(x, y);
    all.add(x, y);
  }
  for (auto i : b.points) {
    const double x = std::log(data.points[i].s), y = std::log(data.points[i].n);
    s2.add(x, y);
    all.add(x, y);
  }
  c.df_int = static_cast<int>(n1 + n2 - 3);
  const double Sxx_w = s1.Sxx() + s2.Sxx(), Sxy_w = s1.Sxy() + s2.Sxy();
  const double sse_par = std::max(0.0, s1.Syy() + s2.Syy() - Sxy_w * Sxy_w / Sxx_w);
  const double sse_one = all.sse();
  c.F_int = sse_par > 0 ? (sse_one - sse_par) / (sse_par / c.df_int)
                        : std::numeric_limits<double>::infinity();
  c.F_int = std::max(0.0, c.F_int);
  c.p_int = f_upper_p(c.F_int, 1, c.df_int);
  c.ok = true;
  return c;
}

RegionAnalysis analyze_regions(const NsData& data,
                               const std::optional<std::pair<double, double>>& fine,
                               const std::optional<std::pair<double, double>>& inter) {
  RegionAnalysis ra;
  if (fine.has_value() != inter.has_value())
    throw InputError(fine ? "inter" : "fine",
                     std::string("give both --fine and --inter windows, or neither (missing --") +
                         (fine ? "inter" : "fine") + ")");
  if (fine) {
    for (const auto* w : {&*fine, &*inter}) {
      const char* name = (w == &*fine) ? "fine" : "inter";
      if (!(std::isfinite(w->first) && std::isfinite(w->second) && w->first >= 0 &&
            w->second > w->first))
        throw InputError(name, std::string("--") + name + " window [" + std::to_string(w->first) +
                                   ", " + std::to_string(w->second) +
                                   "]: need finite 0 ≤ LO < HI");
    }
    ra.method = "given";
    ra.fine = fit_region(data, points_in_window(data, fine->first, fine->second));
    ra.intermediate = fit_region(data, points_in_window(data, inter->first, inter->second));
    // Report the window asked for, not just the covered span.
    ra.fine.window = *fine;
    ra.intermediate.window = *inter;
  } else {
    ra.method = "auto";
    const std::size_t N = data.points.size();
    std::vector<double> x(N), y(N);
    for (std::size_t i = 0; i < N; ++i) {
      x[i] = std::log(data.points[i].s);
      y[i] = std::log(data.points[i].n);
    }
    // Segmented regression: optional head [0,h) (h = 0 or 2..3: a resolution/dust range below
    // the fines), fine [h,k), intermediate [k,m), optional tail [m,N) (the boulders), each
    // with its own line; minimum BIC = N ln(SSE/N) + p ln N with p = 3 per segment − 1.
    std::vector<Sums> prefix(N + 1);
    for (std::size_t i = 0; i < N; ++i) {
      prefix[i + 1] = prefix[i];
      prefix[i + 1].add(x[i], y[i]);
    }
    auto seg_sse = [&](std::size_t a, std::size_t b) {
      if (b - a < 3) return 0.0;  // two points lie on their line
      Sums s;
      const Sums &hi = prefix[b], &lo = prefix[a];
      s.n = hi.n - lo.n;
      s.sx = hi.sx - lo.sx;
      s.sy = hi.sy - lo.sy;
      s.sxx = hi.sxx - lo.sxx;
      s.sxy = hi.sxy - lo.sxy;
      s.syy = hi.syy - lo.syy;
      return s.sse();
    };
    double best_bic = std::numeric_limits<double>::infinity();
    std::size_t bh = 0, bk = 0, bm = 0;
    auto seg_slope = [&](std::size_t a, std::size_t b) {
      const Sums &hi = prefix[b], &lo = prefix[a];
      Sums s;
      s.n = hi.n - lo.n;
      s.sx = hi.sx - lo.sx;
      s.sy = hi.sy - lo.sy;
      s.sxx = hi.sxx - lo.sxx;
      s.sxy = hi.sxy - lo.sxy;
      return s.Sxx() > 0 ? s.Sxy() / s.Sxx() : 0.0;
    };
    for (std::size_t h : {std::size_t{0}, std::size_t{2}, std::size_t{3}}) {
      // A head is an under-resolved range: flatter than any fragmentation exponent (> −1).
      if (h > 0 && (h + 6 > N || !(seg_slope(0, h) > -1))) continue;
      for (std::size_t k = h + 3; k + 3 <= N; ++k) {
        for (std::size_t m = k + 3; m <= N; ++m) {
          const std::size_t T = N - m;
          if (T == 1) continue;
          const double sse = seg_sse(0, h) + seg_sse(h, k) + seg_sse(k, m) + seg_sse(m, N);
          const int n_seg = 2 + (T > 0) + (h > 0);
          const double bic = N * std::log(std::max(sse, 1e-300) / N) +
                             (3.0 * n_seg - 1) * std::log(static_cast<double>(N));
          if (bic < best_bic) {
            best_bic = bic;
            bh = h;
            bk = k;
            bm = m;
          }
        }
      }
    }
    if (bm == 0) {
      ra.fine.reason = ra.intermediate.reason =
          "automatic regions need ≥ 6 n(s) points; got " + std::to_string(N);
    } else {
      std::vector<std::size_t> f, in;
      for (std::size_t i = bh; i < bk; ++i) f.push_back(i);
      for (std::size_t i = bk; i < bm; ++i) in.push_back(i);
      ra.fine = fit_region(data, f);
      ra.intermediate = fit_region(data, in);
      ra.excluded_head = bh;
      ra.excluded_tail = N - bm;
      // Is the fine/intermediate break real? Chow test: two lines against one on [h, m).
      const double sse1 = seg_sse(bh, bm), sse2 = ra.fine.line.sse + ra.intermediate.line.sse;
      const double dof = bm - bh - 4.0;
      if (sse2 > 0 && dof > 0) {
        ra.break_F = std::max(0.0, (sse1 - sse2) / 2 / (sse2 / dof));
        ra.break_p = f_upper_p(*ra.break_F, 2, dof);
        if (!(*ra.break_p < 0.05))
          ra.warnings.push_back("automatic regions: the break between fine and intermediate is "
                                "not significant (Chow test p = " +
                                std::to_string(*ra.break_p) + ")");
      }
    }
  }
  if (!ra.fine.ok) ra.warnings.push_back("fine region: " + ra.fine.reason);
  if (!ra.intermediate.ok) ra.warnings.push_back("intermediate region: " + ra.intermediate.reason);
  ra.comparison = compare_regions(data, ra.fine, ra.intermediate);
  return ra;
}

namespace {
nlohmann::json region_json(const Region& r) {
  nlohmann::json j;
  if (!r.ok) {
    j["status"] = "failed";
    j["reason"] = r.reason;
    j["n_points"] = r.points.size();
    j["window_mm"] = {finite_or_null(r.window.first), finite_or_null(r.window.second)};
    for (const char* k : {"slope", "slope_err", "lnC", "lnC_err", "r2", "adj_r2"}) j[k] = nullptr;
    return j;
  }
  j["status"] = "ok";
  j["slope"] = finite_or_null(r.line.slope);
  j["slope_err"] = finite_or_null(r.line.slope_err);
  j["lnC"] = finite_or_null(r.line.intercept);
  j["lnC_err"] = finite_or_null(r.line.intercept_err);
  j["n_points"] = r.points.size();
  j["r2"] = finite_or_null(r.line.r2);
  j["adj_r2"] = finite_or_null(r.line.adj_r2);
  j["residual_sd"] = finite_or_null(std::sqrt(r.line.residual_var));
  j["window_mm"] = {finite_or_null(r.window.first), finite_or_null(r.window.second)};
  j["s_range"] = {finite_or_null(r.s_range.first), finite_or_null(r.s_range.second)};
  return j;
}
}  // namespace

nlohmann::json to_json(const RegionAnalysis& r) {
  nlohmann::json j;
  j["method"] = r.method;
  j["fine"] = region_json(r.fine);
  j["intermediate"] = region_json(r.intermediate);
  nlohmann::json c;
  const Comparison& k = r.comparison;
  if (k.ok) {
    c["status"] = "ok";
  } else {
    c["status"] = "failed";
    c["reason"] = k.reason;
  }
  auto put = [&](const char* name, double v) { c[name] = k.ok ? finite_or_null(v) : nullptr; };
  put("F_resvar", k.F_resvar);
  put("p_resvar", k.p_resvar);
  put("F_grad", k.F_grad);
  put("p_grad", k.p_grad);
  put("F_int", k.F_int);
  put("p_int", k.p_int);
  if (k.ok) {
    c["df_resvar"] = {k.df_resvar_num, k.df_resvar_den};
    c["df_grad"] = {1, k.df_grad};
    c["df_int"] = {1, k.df_int};
  }
  j["comparison"] = c;
  if (r.method == "auto") {
    j["excluded_head_points"] = r.excluded_head;
    j["excluded_tail_points"] = r.excluded_tail;
  }
  if (r.break_F) {
    j["break_F"] = finite_or_null(*r.break_F);
    j["break_p"] = finite_or_null(*r.break_p);
  }
  j["lnC_convention"] =
      "ln n = lnC + slope ln s with the Appendix A prefactor C = 1 and MPF in percent; the "
      "thesis's ln C equals this + ln(1e5) for sieve data";
  j["warnings"] = r.warnings;
  return j;
}

}  // namespace brisance::analysis
