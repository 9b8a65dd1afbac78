#include "engine/analysis/estimators_mpf.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Dense>

namespace brisance::analysis {

namespace {

constexpr double kAlpha = 5.0 / 3.0;
constexpr int kScreensPerDecade = 20;
constexpr std::size_t kBoulderCandidates = 20;
constexpr double kBetaMin = 2.02, kBetaMax = 8.0;

struct Screens {
  std::vector<double> r, mpf;
};

struct Params {
  double f_cr = 0, f_bm = 0, beta = 3, r_max = 1;
};

/// The two shape functions of the model at r (their coefficients are f_cr and f_bm).
inline void shapes(double r, double beta, double r_max, double r_grain, double& g_cr,
                   double& g_bm) {
  g_cr = 1.0 - std::pow(r / r_grain, 6.0 - 3.0 * beta);
  g_bm = std::pow(std::min(1.0, r / r_max), 6.0 - 3.0 * kAlpha);
}

/// Least squares of mpf ≈ f_cr g_cr + f_bm g_bm for fixed shapes over the triangle of mass
/// fractions f_cr, f_bm ≥ 0, f_cr + f_bm ≤ cap (cap = 1 − the boulder fragments' mass: what is
/// left for crushing and branching–merging); returns SSE.
double best_amplitudes(const Screens& s, double beta, double r_max, double r_grain, double cap,
                       Params& p) {
  double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0, yy = 0;
  for (std::size_t k = 0; k < s.r.size(); ++k) {
    double g1, g2;
    shapes(s.r[k], beta, r_max, r_grain, g1, g2);
    a11 += g1 * g1; a12 += g1 * g2; a22 += g2 * g2;
    b1 += g1 * s.mpf[k]; b2 += g2 * s.mpf[k]; yy += s.mpf[k] * s.mpf[k];
  }
  // SSE of (x1, x2): yy − 2(b·x) + xᵀAx, a convex quadratic: its minimum over the triangle is
  // the unconstrained one when feasible, else the best of the three edges' minima.
  auto sse = [&](double x1, double x2) {
    return yy - 2 * (b1 * x1 + b2 * x2) + a11 * x1 * x1 + 2 * a12 * x1 * x2 + a22 * x2 * x2;
  };
  double best = INFINITY, x1 = 0, x2 = 0;
  auto consider = [&](double u1, double u2) {
    u1 = std::clamp(u1, 0.0, cap);
    u2 = std::clamp(u2, 0.0, cap - u1);
    const double e = sse(u1, u2);
    if (e < best) {
      best = e;
      x1 = u1;
      x2 = u2;
    }
  };
  const double det = a11 * a22 - a12 * a12;
  if (det > 1e-14 * a11 * a22) {
    const double u1 = (a22 * b1 - a12 * b2) / det, u2 = (a11 * b2 - a12 * b1) / det;
    if (u1 >= 0 && u2 >= 0 && u1 + u2 <= cap) consider(u1, u2);
  }
  if (a11 > 0) consider(b1 / a11, 0);  // f_bm = 0
  if (a22 > 0) consider(0, b2 / a22);  // f_cr = 0
  // f_cr + f_bm = cap: x1 = t, x2 = cap − t.
  const double qa = a11 - 2 * a12 + a22, qb = (b1 - b2) - cap * (a12 - a22);
  if (qa > 0) consider(qb / qa, cap - std::clamp(qb / qa, 0.0, cap));
  consider(0, 0);
  p = {x1, x2, beta, r_max};
  return std::max(best, 0.0);
}

/// Grid over (β, ln r_max), zoomed in three times around the best point.
Params minimize(const Screens& s, double r_grain, double r_hi, double cap, double& sse_out) {
  const double lr_lo = std::log(r_grain * 1.01), lr_hi = std::log(r_hi);
  double b_lo = kBetaMin, b_hi = kBetaMax, l_lo = lr_lo, l_hi = lr_hi;
  Params best;
  double best_sse = INFINITY;
  for (int round = 0; round < 4; ++round) {
    const int nb = round == 0 ? 60 : 21, nl = round == 0 ? 80 : 21;
    for (int ib = 0; ib < nb; ++ib)
      for (int il = 0; il < nl; ++il) {
        const double beta = b_lo + (b_hi - b_lo) * ib / (nb - 1);
        const double r_max = std::exp(l_lo + (l_hi - l_lo) * il / (nl - 1));
        Params p;
        const double e = best_amplitudes(s, beta, r_max, r_grain, cap, p);
        if (e < best_sse) {
          best_sse = e;
          best = p;
        }
      }
    const double db = 2 * (b_hi - b_lo) / (nb - 1), dl = 2 * (l_hi - l_lo) / (nl - 1);
    b_lo = std::max(kBetaMin, best.beta - db);
    b_hi = std::min(kBetaMax, best.beta + db);
    l_lo = std::max(lr_lo, std::log(best.r_max) - dl);
    l_hi = std::min(lr_hi, std::log(best.r_max) + dl);
  }
  sse_out = best_sse;
  return best;
}

/// Fits the model to the screens (all below r_hi) and fills `out`'s fit fields.
void fit_screens(const Screens& s, double r_grain_mm, double r_hi, MpfEq3& out) {
  out.n_screens = s.r.size();
  if (s.r.size() < 5) {
    out.reason = "fewer than 5 screens between r_grain and the smallest boulder";
    out.boulders = out.boulders_direct;
    return;
  }
  out.window_lo_mm = s.r.front();
  out.window_hi_mm = s.r.back();
  double sse = 0;
  const Params p = minimize(s, r_grain_mm, r_hi, 1.0 - out.boulders_direct, sse);
  out.crushing = p.f_cr;
  out.branching_merging = p.f_bm;
  out.boulders = 1.0 - p.f_cr - p.f_bm;
  out.beta = p.beta;
  out.r_max_mm = p.r_max;
  const double r10 = r_grain_mm * std::cbrt(10.0);
  out.branching_merging_lt10 = p.f_bm * std::pow(std::min(1.0, r10 / p.r_max), 6 - 3 * kAlpha);
  const std::size_t m = s.r.size();
  out.rms = std::sqrt(sse / m);
  // Errors: s²(JᵀJ)⁻¹ of the residuals in (f_cr, f_bm, β, r_max), numerical Jacobian. Without
  // crushing β has no influence and is left out.
  const bool with_beta = p.f_cr > 1e-6;
  const int q = with_beta ? 4 : 3;
  if (m > static_cast<std::size_t>(q)) {
    Eigen::MatrixXd J(m, q);
    for (std::size_t k = 0; k < m; ++k) {
      double g1, g2;
      shapes(s.r[k], p.beta, p.r_max, r_grain_mm, g1, g2);
      J(k, 0) = g1;
      J(k, 1) = g2;
      const double hr = 1e-6 * p.r_max;
      J(k, 2) = (mpf_eq3_model(s.r[k], p.f_cr, p.f_bm, p.beta, p.r_max + hr, r_grain_mm) -
                 mpf_eq3_model(s.r[k], p.f_cr, p.f_bm, p.beta, p.r_max - hr, r_grain_mm)) /
                (2 * hr);
      if (with_beta) {
        const double hb = 1e-6;
        J(k, 3) = (mpf_eq3_model(s.r[k], p.f_cr, p.f_bm, p.beta + hb, p.r_max, r_grain_mm) -
                   mpf_eq3_model(s.r[k], p.f_cr, p.f_bm, p.beta - hb, p.r_max, r_grain_mm)) /
                  (2 * hb);
      }
    }
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(JtJ);
    if (lu.isInvertible()) {
      const Eigen::MatrixXd cov = (sse / (m - q)) * lu.inverse();
      out.crushing_err = std::sqrt(std::max(cov(0, 0), 0.0));
      out.branching_merging_err = std::sqrt(std::max(cov(1, 1), 0.0));
      out.boulders_err = std::sqrt(std::max(cov(0, 0) + cov(1, 1) + 2 * cov(0, 1), 0.0));
      out.r_max_err_mm = std::sqrt(std::max(cov(2, 2), 0.0));
      out.beta_err = with_beta ? std::sqrt(std::max(cov(3, 3), 0.0)) : -1;
    } else {
      out.warnings.push_back("the fit's parameters are not all identified: no errors");
      out.crushing_err = out.branching_merging_err = out.boulders_err = out.r_max_err_mm = -1;
      out.beta_err = -1;
    }
  }
  if (!with_beta) out.warnings.push_back("no crushing term (f_cr = 0): β not identified");
  if (p.r_max >= 0.999 * r_hi)
    out.warnings.push_back("r_max at the smallest boulder: the branching–merging range may "
                           "reach into the boulders");
  if (out.boulders < 0) out.warnings.push_back("f_cr + f_bm > 1: no mass left for boulders");
  out.ok = true;
}

}  // namespace

double mpf_eq3_model(double r_mm, double f_cr, double f_bm, double beta, double r_max_mm,
                     double r_grain_mm) {
  double g1, g2;
  shapes(r_mm, beta, r_max_mm, r_grain_mm, g1, g2);
  return f_cr * g1 + f_bm * g2;
}

MpfEq3 fit_mpf_eq3(const std::vector<double>& diameter_mm, const std::vector<double>& mass,
                   double r_grain_mm) {
  MpfEq3 out;
  out.r_grain_mm = r_grain_mm;
  const std::size_t n = diameter_mm.size();
  if (n != mass.size() || n < 3 || !(r_grain_mm > 0)) {
    out.reason = n < 3 ? "fewer than 3 fragments" : "inconsistent input";
    return out;
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return diameter_mm[a] > diameter_mm[b]; });
  const double total = std::accumulate(mass.begin(), mass.end(), 0.0);
  // Boulders: the largest fragments down to the widest size gap among the largest few.
  const std::size_t K = std::min(kBoulderCandidates, n - 1);
  std::size_t k_best = 1;
  double gap_best = 0;
  for (std::size_t k = 1; k <= K; ++k) {
    const double gap = diameter_mm[order[k - 1]] / diameter_mm[order[k]];
    if (gap > gap_best) {
      gap_best = gap;
      k_best = k;
    }
  }
  out.boulder_fragments = k_best;
  for (std::size_t k = 0; k < k_best; ++k) out.boulders_direct += mass[order[k]] / total;
  const double r_hi = diameter_mm[order[k_best - 1]];  // smallest boulder: screens below it
  // Data MPF at log-spaced screens in (r_grain, r_hi).
  std::vector<std::size_t> asc(order.rbegin(), order.rend());
  Screens s;
  const double step = std::pow(10.0, 1.0 / kScreensPerDecade);
  double passed = 0;
  std::size_t next = 0;
  for (double r = r_grain_mm * step; r < r_hi; r *= step) {
    while (next < n && diameter_mm[asc[next]] <= r) passed += mass[asc[next++]];
    s.r.push_back(r);
    s.mpf.push_back(passed / total);
  }
  fit_screens(s, r_grain_mm, r_hi, out);
  return out;
}


MpfEq3 fit_mpf_eq3_curve(const std::vector<std::pair<double, double>>& mpf, double r_grain_mm) {
  MpfEq3 out;
  out.r_grain_mm = r_grain_mm;
  Screens s;
  double r_hi = 0;
  for (const auto& [r, f] : mpf) {
    if (!(r > r_grain_mm)) continue;
    if (f >= 1.0) {  // the top of the curve: everything passes, nothing to fit there
      r_hi = r;
      break;
    }
    s.r.push_back(r);
    s.mpf.push_back(f);
    r_hi = r * 1.0001;
  }
  if (!(r_grain_mm > 0) || s.r.empty()) {
    out.reason = "no screens above r_grain";
    return out;
  }
  fit_screens(s, r_grain_mm, r_hi, out);
  return out;
}

}  // namespace brisance::analysis
