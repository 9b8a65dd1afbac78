#pragma once
// The three-term fragment size laws of Papers II and IV and their nonlinear fits.
//   Eq. 3.1 (crushing fines):          n = C1 s^-β + C2 s^-α e^{-s/s_i} + C3 e^{-s/s_b}
//   Eq. 3.2 (branching-merging fines): n = C1 s^-α e^{-s/s_f} + C2 s^-α e^{-s/s_i} + C3 e^{-s/s_b}
// Fitted in log space (residual √w (ln model − ln n)) by Levenberg–Marquardt with positive
// parameters in log form and the orderings built into the parameterisation:
// β = α + e^u (β ≥ α), ln s_i = ln s_f + e^v (s_i ≥ s_f). A term may be left out (e.g. no
// boulders), so model selection can compare variants by AICc.
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "engine/analysis/ns_data.h"

namespace brisance::analysis {

enum class Law { eq3_1, eq3_2 };
const char* law_name(Law law);

/// Which terms a variant has: F (fines: crushing or branching-merging), I (intermediate),
/// B (boulders). F is always present.
struct LawSpec {
  Law law = Law::eq3_2;
  bool intermediate = true;
  bool boulders = true;
};
std::string spec_name(const LawSpec& spec);

/// Physical parameters; a value is NaN when the variant does not have it.
struct LawParams {
  double lnC1 = NAN, lnC2 = NAN, lnC3 = NAN;
  double alpha = NAN, beta = NAN, s_f = NAN, s_i = NAN, s_b = NAN;
};

/// The internal parameter vector θ ↔ physical parameters.
int n_params(const LawSpec& spec);
LawParams to_physical(const LawSpec& spec, const Eigen::VectorXd& theta);
/// Inverse of to_physical for starting values (orderings are enforced by nudging).
Eigen::VectorXd from_physical(const LawSpec& spec, const LawParams& p);

/// ln of each term at s (−inf for an absent term), and ln of their sum.
struct TermLogs {
  double fines = -INFINITY, intermediate = -INFINITY, boulders = -INFINITY;
  double total() const;
};
TermLogs term_logs(const LawSpec& spec, const LawParams& p, double s);

/// Start points in physical form, seeded from the straight-line region fits.
struct Seeds {
  double alpha = 5.0 / 3, beta = 2.2;
  double lnC_fine = 0, lnC_inter = 0;
  double s_break = 10;    ///< s at the end of the fine region
  double s_inter_end = 1e3;  ///< s at the end of the intermediate region
  double s_max = 1e5;     ///< largest s in the data
  double ln_n_at_max = 0;
};

struct LawFit {
  LawSpec spec;
  bool converged = false;
  bool usable = false;       ///< finite residuals and enough points for AICc
  std::string status_text;   ///< LM status
  Eigen::VectorXd theta;
  LawParams params;
  LawParams errors;          ///< standard errors (NaN: not available)
  std::vector<std::string> param_names;  ///< order of `correlation`
  Eigen::MatrixXd correlation;
  double beta_minus_alpha = NAN, beta_minus_alpha_err = NAN;  ///< Eq. 3.1 with intermediate
  double wssr = NAN, r2 = NAN, adj_r2 = NAN, residual_sd = NAN, aicc = NAN;
  int n_points = 0, n_params = 0, n_starts = 0;
  std::vector<std::string> warnings;
};

/// Best of several LM starts for one variant. Needs n_points > n_params + 2 for AICc.
LawFit fit_law(const NsData& data, const LawSpec& spec, const Seeds& seeds);

/// ln of the model compared with point `p` (a bin average when p.bin_average).
double model_log_at(const LawSpec& spec, const LawParams& params, const NsPoint& p);

/// Mass (∫ s n_term ds) of each term over [s_lo, s_hi], as fractions of their sum.
struct MassFractions {
  double fines = NAN, intermediate = NAN, boulders = NAN;
};
MassFractions mass_fractions(const LawSpec& spec, const LawParams& p, double s_lo, double s_hi);

}  // namespace brisance::analysis
