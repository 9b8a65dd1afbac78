#include "engine/analysis/estimators_ns.h"

#include <cmath>

#include <Eigen/Dense>

#include "engine/analysis/linreg.h"

namespace brisance::analysis {

const char* to_string(FinesWeighting w) {
  return w == FinesWeighting::unweighted ? "unweighted" : "inv_sqrt_ln_s";
}

namespace {

struct Window {
  std::vector<double> s, ln_s, ln_n;
};

Window select(const NsData& d, double s_min, double s_max) {
  Window w;
  for (const NsPoint& p : d.points) {
    if (!(p.n > 0) || p.s < s_min || p.s > s_max) continue;
    w.s.push_back(p.s);
    w.ln_s.push_back(std::log(p.s));
    w.ln_n.push_back(std::log(p.n));
  }
  return w;
}

/// Weighted least squares y ≈ X c (weights w): coefficients, covariance σ²(XᵀWX)⁻¹ with
/// σ² = Σ w r² / (n − p) (weights are relative), weighted SSE and total sum of squares.
struct Lsq {
  Eigen::VectorXd c;
  Eigen::MatrixXd cov;
  double sse = 0, sst = 0;
  bool ok = false;
};
Lsq weighted_lsq(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& w) {
  Lsq out;
  const Eigen::Index n = X.rows(), p = X.cols();
  if (n <= p) return out;
  const Eigen::VectorXd sw = w.array().sqrt();
  const Eigen::MatrixXd A = sw.asDiagonal() * X;
  const Eigen::VectorXd b = sw.asDiagonal() * y;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < p) return out;
  out.c = qr.solve(b);
  const Eigen::VectorXd r = b - A * out.c;
  out.sse = r.squaredNorm();
  const double y_mean = (w.array() * y.array()).sum() / w.sum();
  out.sst = (w.array() * (y.array() - y_mean).square()).sum();
  const Eigen::MatrixXd AtA = A.transpose() * A;
  out.cov = (out.sse / static_cast<double>(n - p)) * AtA.inverse();
  out.ok = out.c.allFinite() && out.cov.allFinite();
  return out;
}

double adjusted_r2(double sse, double sst, std::size_t n, std::size_t p) {
  if (!(sst > 0) || n <= p) return 1.0;
  return 1 - (sse / sst) * (static_cast<double>(n) - 1) / static_cast<double>(n - p);
}

}  // namespace

FinesRegression fines_regression(const NsData& d, FinesWeighting weighting, double s_min,
                                 double s_max) {
  FinesRegression f;
  f.weighting = weighting;
  Window win = select(d, s_min, s_max);
  if (weighting == FinesWeighting::inv_sqrt_ln_s) {
    // ln s < 0 has no real weight; those points (sieve data below s = 1) are left out.
    Window kept;
    for (std::size_t k = 0; k < win.s.size(); ++k)
      if (win.s[k] >= 1) {
        kept.s.push_back(win.s[k]);
        kept.ln_s.push_back(win.ln_s[k]);
        kept.ln_n.push_back(win.ln_n[k]);
      }
    win = kept;
  }
  f.n_points = win.s.size();
  if (!win.s.empty()) {
    f.s_lo = win.s.front();
    f.s_hi = win.s.back();
  }
  // The point fitted exactly under the 1/√(ln s) weights (s = 1), if present.
  const bool pinned = weighting == FinesWeighting::inv_sqrt_ln_s && !win.s.empty() &&
                      win.ln_s.front() == 0.0;
  // Fits with (with_cutoff) or without the −b·s term.
  enum class Outcome { ok, rising_tail, underdetermined };
  auto fit = [&](bool with_cutoff) {
    const std::size_t p = with_cutoff ? 3 : 2;  // free coefficients (before the constraint)
    const std::size_t first = pinned ? 1 : 0;
    const std::size_t m = win.s.size() - first;  // rows of the (reduced) problem
    const std::size_t q = pinned ? p - 1 : p;    // unknowns of the reduced problem
    if (m <= q) return Outcome::underdetermined;
    Eigen::MatrixXd X(m, q);
    Eigen::VectorXd y(m), w(m);
    for (std::size_t r = 0; r < m; ++r) {
      const std::size_t k = r + first;
      w[r] = weighting == FinesWeighting::unweighted ? 1.0 : 1.0 / std::sqrt(win.ln_s[k]);
      if (pinned) {
        // ln n1 = ln C1 − b: eliminate ln C1 = ln n1 + b.
        y[r] = win.ln_n[k] - win.ln_n[0];
        X(r, 0) = -win.ln_s[k];
        if (with_cutoff) X(r, 1) = -(win.s[k] - win.s[0]);
      } else {
        y[r] = win.ln_n[k];
        X(r, 0) = 1.0;
        X(r, 1) = -win.ln_s[k];
        if (with_cutoff) X(r, 2) = -win.s[k];
      }
    }
    const Lsq l = weighted_lsq(X, y, w);
    if (!l.ok) return Outcome::underdetermined;
    // Back to (ln C1, α, b) with their covariance.
    Eigen::VectorXd c(3);
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(3, 3);
    if (pinned) {
      // c = (ln n1 + b, α, b) = T·(α, b) + const.
      Eigen::MatrixXd T = Eigen::MatrixXd::Zero(3, q);
      T(1, 0) = 1;
      if (with_cutoff) {
        T(0, 1) = 1;
        T(2, 1) = 1;
      }
      const Eigen::VectorXd v = T * l.c;
      c << win.ln_n[0] + v[0], v[1], v[2];
      cov = T * l.cov * T.transpose();
    } else {
      c << l.c[0], l.c[1], with_cutoff ? l.c[2] : 0.0;
      cov.topLeftCorner(q, q) = l.cov;
    }
    f.lnC1 = c[0];
    f.lnC1_err = std::sqrt(cov(0, 0));
    f.alpha = c[1];
    f.alpha_err = std::sqrt(cov(1, 1));
    f.cutoff = with_cutoff;
    if (with_cutoff) {
      f.s_f = 1.0 / c[2];
      f.s_f_err = std::sqrt(cov(2, 2)) / (c[2] * c[2]);
    } else {
      f.s_f = INFINITY;
      f.s_f_err = INFINITY;
    }
    f.adj_r2 = adjusted_r2(l.sse, l.sst, m, q);
    return c[2] >= 0 || !with_cutoff ? Outcome::ok : Outcome::rising_tail;
  };
  const Outcome full = fit(true);
  if (full == Outcome::ok) {
    f.ok = true;
  } else if (fit(false) == Outcome::ok) {
    f.ok = true;
    f.warnings.push_back(full == Outcome::rising_tail
                             ? "the fines rise towards s_max (1/s_f < 0): refitted without the "
                               "cut-off term, s_f = ∞"
                             : "too few points for the cut-off term: fitted as a pure power law, "
                               "s_f = ∞");
  } else {
    f.reason = "too few n(s) points with n > 0 in s " + std::to_string(s_min) + "–" +
               std::to_string(s_max) + " (" + std::to_string(win.s.size()) + ")";
  }
  return f;
}

CrushingSlope crushing_slope(const NsData& d, double s_min, double s_max) {
  CrushingSlope c;
  const Window w = select(d, s_min, s_max);
  c.n_points = w.s.size();
  if (!w.s.empty()) {
    c.s_lo = w.s.front();
    c.s_hi = w.s.back();
  }
  const LineFit l = fit_line(w.ln_s, w.ln_n);
  if (!l.ok) {
    c.reason = "fewer than 3 n(s) points with n > 0 in s " + std::to_string(s_min) + "–" +
               std::to_string(s_max);
    return c;
  }
  c.ok = true;
  c.beta = -l.slope;
  c.beta_err = l.slope_err;
  c.lnC = l.intercept;
  c.r2 = l.r2;
  return c;
}

}  // namespace brisance::analysis
