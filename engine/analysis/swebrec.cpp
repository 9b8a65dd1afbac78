#include "engine/analysis/swebrec.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <unsupported/Eigen/LevenbergMarquardt>
#include <unsupported/Eigen/NumericalDiff>

#include "engine/analysis/json_util.h"

namespace brisance::analysis {
namespace {

SwebrecFit from_theta(const Eigen::VectorXd& th, int np) {
  SwebrecFit f;
  f.n_params = np;
  const double lxmax = std::clamp(th[0], -50.0, 50.0);
  f.x_max_mm = std::exp(lxmax);
  f.x50_mm = std::exp(lxmax - std::exp(std::clamp(th[1], -20.0, 5.0)));
  f.b = std::exp(std::clamp(th[2], -10.0, 4.0));
  if (np == 5) {
    f.a = 1 / (1 + std::exp(-std::clamp(th[3], -40.0, 40.0)));
    f.c = std::exp(std::clamp(th[4], -10.0, 4.0));
  }
  return f;
}

struct SwebrecResiduals : Eigen::DenseFunctor<double> {
  std::vector<double> x, P;
  int np;
  SwebrecResiduals(std::vector<double> xs, std::vector<double> ps, int n)
      : Eigen::DenseFunctor<double>(n, static_cast<int>(xs.size())),
        x(std::move(xs)), P(std::move(ps)), np(n) {}
  int operator()(const Eigen::VectorXd& th, Eigen::VectorXd& r) const {
    const SwebrecFit f = from_theta(th, np);
    for (std::size_t i = 0; i < x.size(); ++i) r[i] = swebrec_p(f, x[i]) - P[i];
    return 0;
  }
};

}  // namespace

double swebrec_p(const SwebrecFit& f, double x) {
  if (x >= f.x_max_mm) return 1.0;
  if (x <= 0) return 0.0;
  const double u = std::log(f.x_max_mm / x) / std::log(f.x_max_mm / f.x50_mm);
  double g = std::pow(u, f.b);
  if (f.n_params == 5) {
    const double v = (f.x_max_mm / x - 1) / (f.x_max_mm / f.x50_mm - 1);
    g = f.a * g + (1 - f.a) * std::pow(v, f.c);
  }
  return 1 / (1 + g);
}

SwebrecFit fit_swebrec(const std::vector<std::pair<double, double>>& mpf, int np) {
  SwebrecFit out;
  out.n_params = np;
  std::vector<double> x, P;
  for (const auto& [xi, pi] : mpf) {
    if (!(xi > 0) || !std::isfinite(pi)) continue;
    x.push_back(xi);
    P.push_back(pi);
    if (pi >= 1) break;
  }
  out.n_points = static_cast<int>(x.size());
  if (out.n_points < np + 2) {
    out.reason = "need ≥ " + std::to_string(np + 2) + " MPF points below 100 %, have " +
                 std::to_string(out.n_points);
    return out;
  }
  // x50 by log interpolation; x_max near the first screen that passes everything.
  double x50 = std::sqrt(x.front() * x.back());
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    if (P[i] <= 0.5 && P[i + 1] >= 0.5 && P[i + 1] > P[i]) {
      const double t = (0.5 - P[i]) / (P[i + 1] - P[i]);
      x50 = std::exp(std::log(x[i]) + t * (std::log(x[i + 1]) - std::log(x[i])));
    }
  const double x_top = x.back();
  SwebrecResiduals fun(x, P, np);
  Eigen::NumericalDiff<SwebrecResiduals> nd(fun);
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_th;
  bool best_conv = false;
  for (double fx : {1.0, 1.5, 3.0}) {
    for (double b0 : {1.0, 2.5}) {
      for (double c0 : {1.0}) {
        const double xmax0 = std::max(x_top * fx, x50 * 1.5);
        Eigen::VectorXd th(np);
        th[0] = std::log(xmax0);
        th[1] = std::log(std::log(xmax0 / std::min(x50, xmax0 / 1.1)));
        th[2] = std::log(b0);
        if (np == 5) {
          th[3] = 0.0;
          th[4] = std::log(c0);
        }
        Eigen::LevenbergMarquardt<Eigen::NumericalDiff<SwebrecResiduals>> lm(nd);
        lm.setMaxfev(300 * (np + 1));
        const auto st = lm.minimize(th);
        Eigen::VectorXd r(x.size());
        fun(th, r);
        const double ss = r.squaredNorm();
        using namespace Eigen::LevenbergMarquardtSpace;
        const bool conv = st != TooManyFunctionEvaluation && st != ImproperInputParameters;
        if (std::isfinite(ss) && ss < best) {
          best = ss;
          best_th = th;
          best_conv = conv;
        }
      }
    }
  }
  if (!std::isfinite(best)) {
    out.reason = "no start converged to finite residuals";
    return out;
  }
  SwebrecFit f = from_theta(best_th, np);
  f.ok = true;
  f.converged = best_conv;
  f.n_points = out.n_points;
  double mean = 0;
  for (double p : P) mean += p;
  mean /= P.size();
  double sst = 0;
  for (double p : P) sst += (p - mean) * (p - mean);
  f.r2 = sst > 0 ? 1 - best / sst : 1;
  f.rms = std::sqrt(best / P.size());
  return f;
}

nlohmann::json to_json(const SwebrecFit& f) {
  nlohmann::json j;
  if (!f.ok) {
    j["status"] = "failed";
    j["reason"] = f.reason;
    j["n_points"] = f.n_points;
    return j;
  }
  j["status"] = "ok";
  j["converged"] = f.converged;
  j["x50_mm"] = finite_or_null(f.x50_mm);
  j["x_max_mm"] = finite_or_null(f.x_max_mm);
  j["b"] = finite_or_null(f.b);
  if (f.n_params == 5) {
    j["a"] = finite_or_null(f.a);
    j["c"] = finite_or_null(f.c);
  }
  j["r2"] = finite_or_null(f.r2);
  j["rms"] = finite_or_null(f.rms);
  j["n_points"] = f.n_points;
  return j;
}

}  // namespace brisance::analysis
