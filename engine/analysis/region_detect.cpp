#include "engine/analysis/region_detect.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <boost/math/distributions/students_t.hpp>

namespace brisance::analysis {
namespace {

std::string num(double v, int prec = 3) {
  std::ostringstream o;
  o.precision(prec);
  o << v;
  return o.str();
}

std::string bin_mm(const NsPoint& p) { return num(p.x_lo_mm, 4) + "–" + num(p.x_hi_mm, 4) + " mm"; }

LineSums sums_of(const NsData& d, std::size_t a, std::size_t b) {
  LineSums s;
  for (std::size_t i = a; i < b; ++i) s.add(std::log(d.points[i].s), std::log(d.points[i].n));
  return s;
}

bool any_suspect(const NsData& d, std::size_t a, std::size_t b) {
  for (std::size_t i = a; i < b; ++i)
    if (d.points[i].suspect >= 0) return true;
  return false;
}

// A kink needs crushing fines: n ∝ s^-β with β > 2 (most of the fines' mass in the smallest
// fragments; Paper IV β ≈ 2.2), against ≈ 5/3 for branching–merging.
constexpr double kCrushingExponent = 2.0;

double p_of(const BreakCandidate& c) {
  return c.kind == BreakCandidate::Kind::kink ? c.tests.p_grad : c.tests.p_int;
}

std::string percent(double alpha) { return num(100 * (1 - alpha), 3) + " %"; }

}  // namespace

const char* to_string(BreakCandidate::Kind k) {
  switch (k) {
    case BreakCandidate::Kind::offset: return "offset";
    case BreakCandidate::Kind::kink: return "kink";
    default: return "none";
  }
}

GrownRange grow_range(const NsData& d, std::size_t begin, std::size_t end, bool up, double alpha) {
  GrownRange g{begin, end, ""};
  LineSums s = sums_of(d, begin, end);
  const std::size_t N = d.points.size();
  for (;;) {
    if (up ? g.end >= N : g.begin == 0) {
      g.stop_reason = up ? "reached the largest point" : "reached the smallest point";
      return g;
    }
    const std::size_t j = up ? g.end : g.begin - 1;
    const NsPoint& p = d.points[j];
    if (p.suspect >= 0) {
      g.stop_reason = "the next bin " + bin_mm(p) + " touches a non-monotone sieve row (row " +
                      std::to_string(d.suspect_rows[p.suspect].line) + ")";
      return g;
    }
    const double x = std::log(p.s), y = std::log(p.n);
    const double Sxx = s.Sxx();
    const double resid = y - (s.intercept() + s.slope() * x);
    const double dof = s.n - 2;
    const double var = s.sse() / dof;
    const double xm = s.sx / s.n;
    const double se = std::sqrt(var * (1 + 1 / s.n + (x - xm) * (x - xm) / Sxx));
    boost::math::students_t dist(dof);
    const double t_crit = boost::math::quantile(boost::math::complement(dist, alpha / 2));
    // A region on an exact line (no residual at all) accepts only points on that line.
    const bool inside = se > 0 ? std::abs(resid) <= t_crit * se : std::abs(resid) <= 1e-9;
    if (!inside) {
      g.stop_reason = "the next bin " + bin_mm(p) + " lies outside the " + percent(alpha) +
                      " prediction interval of the region's line (|t| = " +
                      num(se > 0 ? std::abs(resid) / se : std::numeric_limits<double>::infinity()) +
                      " > " + num(t_crit) + ")";
      return g;
    }
    s.add(x, y);
    if (up) {
      ++g.end;
    } else {
      --g.begin;
    }
  }
}

Detection detect_two_regions(const NsData& d, const DetectOptions& o) {
  Detection det;
  const std::size_t N = d.points.size(), m0 = std::max<std::size_t>(o.min_points, 3);
  const double alpha = o.alpha;
  for (std::size_t k = m0; k + m0 <= N; ++k) {
    if (any_suspect(d, k - m0, k + m0)) continue;
    BreakCandidate c;
    c.k = k;
    c.fine = grow_range(d, k - m0, k, false, alpha);
    c.inter = grow_range(d, k, k + m0, true, alpha);
    const LineSums a = sums_of(d, c.fine.begin, k), b = sums_of(d, k, c.inter.end);
    c.fine_slope = a.slope();
    c.inter_slope = b.slope();
    c.tests = napier_munn(a, b);
    if (!c.tests.ok) continue;
    c.break_mm = d.points[k - 1].x_hi_mm;
    c.in_table_e = !o.table_e_mm || (c.break_mm >= o.table_e_mm->first * (1 - 1e-9) &&
                                     c.break_mm <= o.table_e_mm->second * (1 + 1e-9));
    if (c.tests.p_grad < alpha && c.fine_slope < c.inter_slope &&
        -c.fine_slope > kCrushingExponent) {
      c.kind = BreakCandidate::Kind::kink;
    } else if (c.tests.p_int < alpha && c.tests.offset < 0) {
      c.kind = BreakCandidate::Kind::offset;
    }
    det.candidates.push_back(c);
  }
  if (det.candidates.empty()) {
    det.reason = "automatic regions need two ranges of ≥ " + std::to_string(m0) +
                 " usable n(s) points; got " + std::to_string(N) + " points";
    return det;
  }
  using Kind = BreakCandidate::Kind;
  // The most significant break ending the fine region inside the Table E limits, else outside.
  std::optional<std::size_t> best;
  bool best_inside = true;
  for (bool inside : {true, false}) {
    for (std::size_t i = 0; i < det.candidates.size(); ++i) {
      const auto& c = det.candidates[i];
      if (c.in_table_e != inside || c.kind == Kind::none) continue;
      if (!best || p_of(c) < p_of(det.candidates[*best])) best = i;
    }
    if (best) {
      best_inside = inside;
      break;
    }
  }
  const std::string limits =
      o.table_e_mm ? num(o.table_e_mm->first) + "–" + num(o.table_e_mm->second) + " mm" : "";
  if (!best) {
    // Nothing significant: the smallest offset p-value, preferring the Table E limits.
    for (bool inside : {true, false}) {
      for (std::size_t i = 0; i < det.candidates.size(); ++i) {
        const auto& c = det.candidates[i];
        if (c.in_table_e != inside) continue;
        if (!best || c.tests.p_int < det.candidates[*best].tests.p_int) best = i;
      }
      if (best) break;
    }
    det.warnings.push_back("automatic regions: no candidate break is significant at " +
                           num(100 * alpha) + " % (offset p = " +
                           num(det.candidates[*best].tests.p_int) + " at " +
                           num(det.candidates[*best].break_mm, 4) +
                           " mm is the smallest); the regions are reported but the data do not "
                           "support a break");
  } else if (!best_inside && o.table_e_mm) {
    det.warnings.push_back("automatic regions: no significant break ends the fine region inside "
                           "the Table E limits " + limits + "; the break at " +
                           num(det.candidates[*best].break_mm, 4) + " mm was chosen");
  }
  det.chosen = *best;
  BreakCandidate& ch = det.candidates[*best];
  ch.chosen = true;
  const std::string where = o.table_e_mm ? (ch.in_table_e ? " inside the Table E limits " + limits
                                                          : " (outside the Table E limits " +
                                                                limits + ")")
                                         : "";
  if (ch.kind == Kind::none) {
    ch.reason = "chosen although not significant: smallest offset p-value";
  } else {
    ch.reason = std::string("chosen: the most significant break, ") +
                (ch.kind == Kind::offset ? "an " : "a ") + to_string(ch.kind) +
                " (p = " + num(p_of(ch)) + ")" + where;
  }
  for (auto& c : det.candidates) {
    if (c.chosen) continue;
    const std::string vs = " than the chosen break at " + num(ch.break_mm, 4) + " mm";
    if (c.kind == Kind::none) {
      std::string r = "no significant break: offset p = " + num(c.tests.p_int) +
                      ", gradient p = " + num(c.tests.p_grad);
      if (c.tests.p_int < alpha && c.tests.offset >= 0)
        r += "; the intermediate line lies above the fine line (an upward step, as where the "
             "boulders begin)";
      if (c.tests.p_grad < alpha && !(c.fine_slope < c.inter_slope && -c.fine_slope > kCrushingExponent))
        r += "; the gradients differ, but the fine exponent " + num(-c.fine_slope) +
             " is not a crushing one (> 2, steeper than the intermediate)";
      c.reason = r;
    } else if (ch.kind != Kind::none && c.in_table_e != ch.in_table_e) {
      c.reason = "outside the Table E limits " + limits +
                 ", and a significant break lies inside them";
    } else {
      c.reason = std::string("less significant ") + to_string(c.kind) + " (p = " +
                 num(p_of(c)) + ")" + vs + " (p = " + num(p_of(ch)) + ")";
    }
  }
  det.ok = true;
  return det;
}

GrownRange detect_one_region(const NsData& d, const DetectOptions& o) {
  const std::size_t N = d.points.size(), m0 = std::max<std::size_t>(o.min_points, 3);
  GrownRange best{0, 0, "automatic region needs ≥ " + std::to_string(m0) +
                            " usable n(s) points; got " + std::to_string(N)};
  double best_var = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + m0 <= N; ++i) {
    if (any_suspect(d, i, i + m0) || !(sums_of(d, i, i + m0).Sxx() > 0)) continue;
    GrownRange up = grow_range(d, i, i + m0, true, o.alpha);
    GrownRange g = grow_range(d, up.begin, up.end, false, o.alpha);
    g.stop_reason = "below: " + g.stop_reason + "; above: " + up.stop_reason;
    const LineSums s = sums_of(d, g.begin, g.end);
    const double var = s.sse() / (s.n - 2);
    const std::size_t n = g.end - g.begin, nb = best.end - best.begin;
    if (n > nb || (n == nb && var < best_var)) {
      best = g;
      best_var = var;
    }
  }
  return best;
}

}  // namespace brisance::analysis
