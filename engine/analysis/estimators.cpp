#include "engine/analysis/estimators.h"

#include <algorithm>
#include <cmath>

#include "engine/analysis/estimators_mpf.h"
#include "engine/analysis/estimators_ns.h"
#include "engine/analysis/json_util.h"

namespace brisance::analysis {

namespace {

/// An error that could not be estimated (negative or not finite) is null.
nlohmann::json err_or_null(double e) { return e >= 0 ? finite_or_null(e) : nlohmann::json(); }

nlohmann::json to_json(const FinesRegression& f) {
  nlohmann::json j = {{"weighting", to_string(f.weighting)}};
  if (!f.ok) {
    j["status"] = "failed";
    j["reason"] = f.reason;
    return j;
  }
  j["status"] = "ok";
  j["alpha"] = finite_or_null(f.alpha);
  j["alpha_err"] = err_or_null(f.alpha_err);
  j["lnC1"] = finite_or_null(f.lnC1);
  j["lnC1_err"] = err_or_null(f.lnC1_err);
  j["cutoff"] = f.cutoff;
  j["s_f"] = finite_or_null(f.s_f);
  j["s_f_err"] = err_or_null(f.s_f_err);
  j["adj_r2"] = finite_or_null(f.adj_r2);
  j["s_range"] = {f.s_lo, f.s_hi};
  j["n_points"] = f.n_points;
  j["warnings"] = f.warnings;
  return j;
}

nlohmann::json fines_json(const NsData& d, double s_min, double s_max) {
  nlohmann::json j = to_json(fines_regression(d, FinesWeighting::unweighted, s_min, s_max));
  j["passage"] = "Paper IV Table IV: ln n = ln C1 − α ln s − s/s_f over the fines (unweighted)";
  j["weighted"] = to_json(fines_regression(d, FinesWeighting::inv_sqrt_ln_s, s_min, s_max));
  j["weighted"]["passage"] = "Paper IV §IV.B: the same with weights 1/√(ln s)";
  return j;
}

nlohmann::json to_json(const MpfEq3& m) {
  nlohmann::json j = {
      {"passage", "Paper III Eq. 3 and Table 2: MPF(r) = f_cr[1 − (r/r_grain)^(6−3β)] + "
                  "f_bm·min(1, r/r_max)^(6−3α), α = 5/3; boulders = 1 − f_cr − f_bm"}};
  if (!m.ok) {
    j["status"] = "failed";
    j["reason"] = m.reason;
    j["boulder_fragments"] = m.boulder_fragments;
    j["boulders_direct"] = finite_or_null(m.boulders_direct);
    return j;
  }
  j["status"] = "ok";
  j["crushing"] = finite_or_null(m.crushing);
  j["crushing_err"] = err_or_null(m.crushing_err);
  j["branching_merging"] = finite_or_null(m.branching_merging);
  j["branching_merging_err"] = err_or_null(m.branching_merging_err);
  j["boulders"] = finite_or_null(m.boulders);
  j["boulders_err"] = err_or_null(m.boulders_err);
  j["branching_merging_lt10"] = finite_or_null(m.branching_merging_lt10);
  j["r_max_mm"] = finite_or_null(m.r_max_mm);
  j["r_max_err_mm"] = err_or_null(m.r_max_err_mm);
  const bool beta_known = m.beta_err >= 0;
  j["beta"] = beta_known ? finite_or_null(m.beta) : nlohmann::json();
  j["beta_err"] = err_or_null(m.beta_err);
  j["alpha"] = 5.0 / 3.0;
  j["r_grain_mm"] = finite_or_null(m.r_grain_mm);
  j["window_mm"] = {m.window_lo_mm, m.window_hi_mm};
  j["n_screens"] = m.n_screens;
  j["boulder_fragments"] = m.boulder_fragments;
  j["boulders_direct"] = finite_or_null(m.boulders_direct);
  j["rms"] = finite_or_null(m.rms);
  j["warnings"] = m.warnings;
  return j;
}

nlohmann::json to_json(const CrushingSlope& c) {
  nlohmann::json j = {
      {"passage", "Paper II Fig. 4(c): straight-line slope of ln n(s) over 1 ≤ s ≤ 100"}};
  if (!c.ok) {
    j["status"] = "failed";
    j["reason"] = c.reason;
    return j;
  }
  j["status"] = "ok";
  j["beta"] = finite_or_null(c.beta);
  j["beta_err"] = err_or_null(c.beta_err);
  j["lnC"] = finite_or_null(c.lnC);
  j["r2"] = finite_or_null(c.r2);
  j["s_range"] = {c.s_lo, c.s_hi};
  j["n_points"] = c.n_points;
  return j;
}

}  // namespace

nlohmann::json fragment_estimators(const NsData& d, const std::vector<double>& diameter_mm,
                                   const std::vector<double>& volume,
                                   const std::vector<std::uint64_t>& particles, double grain_mm) {
  double r_grain = INFINITY;
  for (std::size_t k = 0; k < particles.size(); ++k)
    if (particles[k] == 1) r_grain = std::min(r_grain, diameter_mm[k]);
  if (!std::isfinite(r_grain)) r_grain = grain_mm;
  return {{"fines_regression", fines_json(d, 1, kFinesMaxParticles)},
          {"mpf_eq3", to_json(fit_mpf_eq3(diameter_mm, volume, r_grain))},
          {"crushing_slope", to_json(crushing_slope(d, 1, 100))}};
}

nlohmann::json sieve_estimators(const NsData& d, std::pair<double, double> fines_s,
                                const std::vector<std::pair<double, double>>& mpf) {
  nlohmann::json j = {{"fines_regression", fines_json(d, fines_s.first, fines_s.second)},
                      {"mpf_eq3", to_json(fit_mpf_eq3_curve(mpf, d.x_min_mm))}};
  j["fines_regression"]["s_window"] = {fines_s.first, fines_s.second};
  return j;
}

}  // namespace brisance::analysis
