#pragma once
// Swebrec fits of the mass passing fraction (thesis Eqs. 1.3–1.5):
//   P(x) = 1 / (1 + f(x)),  x < x_max (P = 1 above)
//   3-parameter: f = [ln(x_max/x) / ln(x_max/x50)]^b
//   5-parameter: f = a [ln(x_max/x)/ln(x_max/x50)]^b + (1−a) [(x_max/x − 1)/(x_max/x50 − 1)]^c
// Least squares on P (fractions), Levenberg–Marquardt with numerical derivatives, several starts;
// x50 < x_max, b, c > 0 and 0 < a < 1 are built into the parameterisation.
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace brisance::analysis {

struct SwebrecFit {
  bool ok = false;
  bool converged = false;
  std::string reason;
  int n_params = 3;
  double x50_mm = 0, x_max_mm = 0, b = 0, a = 1, c = 0;
  double r2 = 0, rms = 0;
  int n_points = 0;
};

double swebrec_p(const SwebrecFit& f, double x_mm);

/// `mpf` as (x_mm, fraction 0–1), ascending x. Points at P = 1 after the first are ignored.
SwebrecFit fit_swebrec(const std::vector<std::pair<double, double>>& mpf, int n_params);

nlohmann::json to_json(const SwebrecFit& f);

}  // namespace brisance::analysis
