#pragma once
// Paper III Eq. 3 (Paper II Eq. 2): the mass passing fraction of the fragments smaller than
// boulders,
//   MPF(r) = f_cr [1 − (r/r_grain)^(6−3β)] + f_bm (r/r_max)^(6−3α),
// fitted to a fragment list's MPF; Table 2 reports its crushing (f_cr), branching–merging (f_bm)
// and boulder (1 − f_cr − f_bm) mass fractions, r_max, and the branching–merging mass in
// fragments of fewer than 10 particles.
//
// Choices the papers leave open, made here and reported with the result:
// - α = 5/3 (the branching–merging exponent; 6 − 3α = 1, the GGS m = 1 of Paper II); β is fitted.
// - The branching–merging term holds f_bm at r ≥ r_max (fragments from one particle up to
//   r_max; larger ones are boulders), so the model is f_cr(…) + f_bm·min(1, r/r_max).
// - Boulders are the fragments above the widest gap (ratio of consecutive volume-equivalent
//   diameters) among the 20 largest; the fit uses the screens below the smallest of them.
// - Screens: 20 per decade from just above r_grain; unweighted least squares in MPF, with
//   f_cr, f_bm ≥ 0 and f_cr + f_bm ≤ 1 − (the boulder fragments' mass): boulders ≥ those.
// - r_grain: the volume-equivalent diameter of the smallest single-particle fragment (the
//   smaller particle of a bidisperse packing; Table 2's last column follows from 2 mm there).
// - Fewer than 10 particles: f_bm·(r_10/r_max), r_10 = r_grain·10^(1/3).
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace brisance::analysis {

struct MpfEq3 {
  bool ok = false;
  std::string reason;
  double crushing = 0, crushing_err = 0;                    ///< f_cr, mass fraction
  double branching_merging = 0, branching_merging_err = 0;  ///< f_bm
  double boulders = 0, boulders_err = 0;                    ///< 1 − f_cr − f_bm
  double branching_merging_lt10 = 0;
  double r_max_mm = 0, r_max_err_mm = 0;
  double beta = 0, beta_err = 0;  ///< err < 0: not identified (no crushing)
  double r_grain_mm = 0;
  double window_lo_mm = 0, window_hi_mm = 0;  ///< screens fitted
  std::size_t n_screens = 0;
  std::size_t boulder_fragments = 0;
  double boulders_direct = 0;  ///< mass fraction of the boulder fragments themselves
  double rms = 0;              ///< residual root mean square, in MPF
  std::vector<std::string> warnings;
};

/// `diameter_mm` and `mass` per fragment (any mass unit), `r_grain_mm` as above.
MpfEq3 fit_mpf_eq3(const std::vector<double>& diameter_mm, const std::vector<double>& mass,
                   double r_grain_mm);

/// The same fit of a given MPF curve [(screen mm, fraction 0–1), ascending] (sieving data):
/// screens above r_grain (the smallest mesh) and below the first that passes everything; no
/// boulder fragments to find.
MpfEq3 fit_mpf_eq3_curve(const std::vector<std::pair<double, double>>& mpf, double r_grain_mm);

/// The model itself (for tests and plots).
double mpf_eq3_model(double r_mm, double f_cr, double f_bm, double beta, double r_max_mm,
                     double r_grain_mm);

}  // namespace brisance::analysis
