// The thesis's estimators against independent references: least-squares solutions computed
// separately (numpy, recorded below with the data) and fragment lists built from Eq. 3 itself.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/analysis/estimators_mpf.h"
#include "engine/analysis/estimators_ns.h"
#include "engine/analysis/fit_api.h"

namespace {

using namespace brisance::analysis;

/// ln n = 7.5 − 1.7 ln s − s/6 plus fixed noise of ±0.1, at 13 sizes (hand-made data).
NsData hand_data() {
  const double s[] = {1, 2, 3, 4, 5, 6, 8, 10, 13, 17, 22, 30, 40};
  const double n[] = {1608.943986, 368.085946,  174.5758136, 97.18660754, 47.97222586,
                      32.26583409, 13.35133054, 7.307773724, 2.417948433, 0.9050220072,
                      0.2437922533, 0.0364419189, 0.00461814699};
  NsData d;
  for (int k = 0; k < 13; ++k) {
    NsPoint p;
    p.s = s[k];
    p.n = n[k];
    p.s_lo = s[k] - 0.5;
    p.s_hi = s[k] + 0.5;
    d.points.push_back(p);
  }
  return d;
}

TEST(FinesRegression, UnweightedMatchesIndependentLeastSquares) {
  // numpy.linalg.lstsq of ln n on [1, −ln s, −s]; errors from σ²(XᵀX)⁻¹.
  const FinesRegression f = fines_regression(hand_data(), FinesWeighting::unweighted, 1, 100);
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_EQ(f.n_points, 13u);
  EXPECT_NEAR(f.lnC1, 7.52248518, 1e-7);
  EXPECT_NEAR(f.lnC1_err, 0.04838013, 1e-7);
  EXPECT_NEAR(f.alpha, 1.72121654, 1e-7);
  EXPECT_NEAR(f.alpha_err, 0.03907161, 1e-7);
  EXPECT_NEAR(f.s_f, 6.081773393890305, 1e-6);
  EXPECT_NEAR(f.s_f_err, 0.13190503926790087, 1e-6);
  EXPECT_NEAR(f.adj_r2, 0.9996895590762319, 1e-9);
  EXPECT_TRUE(f.cutoff);
}

TEST(FinesRegression, InverseSqrtLnSWeightsPinTheFirstPoint) {
  // Reference: numpy weighted least squares with w(s=1) = 1e14 (the limit), and separately the
  // constrained form; both give α = 1.74032203, s_f = 6.133544055.
  const NsData d = hand_data();
  const FinesRegression f = fines_regression(d, FinesWeighting::inv_sqrt_ln_s, 1, 100);
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_NEAR(f.alpha, 1.74032203, 1e-7);
  EXPECT_NEAR(f.alpha_err, 0.02194516, 1e-7);
  EXPECT_NEAR(f.lnC1, 7.5463712102562, 1e-7);
  EXPECT_NEAR(f.s_f, 6.133544055192703, 1e-6);
  EXPECT_NEAR(f.s_f_err, 0.12360322936375849, 1e-6);
  // Through the first point exactly.
  EXPECT_NEAR(f.lnC1 - 1.0 / f.s_f, std::log(d.points[0].n), 1e-12);
}

TEST(FinesRegression, RisingTailDropsTheCutoff) {
  // An exact power law with a tail that rises (n ∝ s^−2.3 e^{+s/50}): 1/s_f < 0 is refused.
  NsData d;
  for (double s : {1.0, 2.0, 3.0, 4.0, 5.0, 7.0, 10.0, 15.0, 20.0, 30.0}) {
    NsPoint p;
    p.s = s;
    p.n = std::exp(5 - 2.3 * std::log(s) + s / 50);
    d.points.push_back(p);
  }
  const FinesRegression f = fines_regression(d, FinesWeighting::unweighted, 1, 100);
  ASSERT_TRUE(f.ok);
  EXPECT_FALSE(f.cutoff);
  EXPECT_TRUE(std::isinf(f.s_f));
  EXPECT_FALSE(f.warnings.empty());
  EXPECT_LT(f.alpha, 2.3);  // the pure power law absorbs the rise
}

TEST(FinesRegression, ExactLawIsRecovered) {
  NsData d;
  for (double s = 1; s <= 60; s += 1) {
    NsPoint p;
    p.s = s;
    p.n = std::exp(8.0 - (5.0 / 3.0) * std::log(s) - s / 9.0);
    d.points.push_back(p);
  }
  for (FinesWeighting w : {FinesWeighting::unweighted, FinesWeighting::inv_sqrt_ln_s}) {
    const FinesRegression f = fines_regression(d, w, 1, 100);
    ASSERT_TRUE(f.ok);
    EXPECT_NEAR(f.alpha, 5.0 / 3.0, 1e-9);
    EXPECT_NEAR(f.s_f, 9.0, 1e-7);
    EXPECT_NEAR(f.lnC1, 8.0, 1e-9);
  }
}

TEST(CrushingSlope, MatchesIndependentLeastSquaresOverItsWindow) {
  const NsData d = hand_data();
  // numpy: slope of ln n on ln s over all 13 points, and over s ≤ 10.
  const CrushingSlope all = crushing_slope(d, 1, 100);
  ASSERT_TRUE(all.ok);
  EXPECT_EQ(all.n_points, 13u);
  EXPECT_NEAR(all.beta, 3.3332248596304797, 1e-9);
  EXPECT_NEAR(all.beta_err, 0.24305120945392153, 1e-9);
  const CrushingSlope small = crushing_slope(d, 1, 10);
  EXPECT_EQ(small.n_points, 8u);
  EXPECT_NEAR(small.beta, 2.3301951888977843, 1e-9);
  EXPECT_NEAR(small.beta_err, 0.08852325210497161, 1e-9);
}

/// A fragment list whose MPF follows Eq. 3 below r_max (fragments filling 4000 log bins) plus
/// four boulders of equal mass well above r_max.
struct Eq3List {
  std::vector<double> d_mm, mass;
};
Eq3List eq3_fragments(double f_cr, double f_bm, double beta, double r_max, double r_grain) {
  Eq3List l;
  const int bins = 4000;
  double prev = 0;
  for (int k = 0; k <= bins; ++k) {
    const double r = r_grain * std::pow(r_max / r_grain, double(k) / bins);
    const double m = mpf_eq3_model(r, f_cr, f_bm, beta, r_max, r_grain);
    l.d_mm.push_back(r);
    l.mass.push_back(m - prev);
    prev = m;
  }
  const double boulders = 1 - f_cr - f_bm;
  for (double d : {95.0, 100.0, 110.0, 120.0}) {
    l.d_mm.push_back(d);
    l.mass.push_back(boulders / 4);
  }
  return l;
}

TEST(MpfEq3, RecoversTheParametersOfItsOwnModel) {
  // Paper III Table 2's 85 MPa row as the truth: 26.5 / 19.6 / 53.9 %, r_max 70.9 mm.
  const Eq3List l = eq3_fragments(0.265, 0.196, 2.6, 70.9, 2.0);
  const MpfEq3 m = fit_mpf_eq3(l.d_mm, l.mass, 2.0);
  ASSERT_TRUE(m.ok) << m.reason;
  EXPECT_EQ(m.boulder_fragments, 4u);
  // The list's total is 1 less the crushing tail beyond r_max, (r_max/r_grain)^(6−3β) f_cr.
  const double total = 1 - 0.265 * std::pow(70.9 / 2.0, 6 - 3 * 2.6);
  EXPECT_NEAR(m.boulders_direct, 0.539 / total, 1e-12);
  EXPECT_NEAR(m.crushing, 0.265, 0.005);
  EXPECT_NEAR(m.branching_merging, 0.196, 0.005);
  EXPECT_NEAR(m.boulders, 0.539, 0.005);
  EXPECT_NEAR(m.r_max_mm, 70.9, 2.0);
  EXPECT_NEAR(m.beta, 2.6, 0.1);
  // Table 2's last column: f_bm·(r_grain·10^{1/3}/r_max) = 19.6 % · 4.309/70.9 = 1.19 %.
  EXPECT_NEAR(m.branching_merging_lt10, 0.196 * 2.0 * std::cbrt(10.0) / 70.9, 0.001);
  EXPECT_LT(m.rms, 0.01);
}

TEST(MpfEq3, NoCrushingLeavesBetaUnidentified) {
  const Eq3List l = eq3_fragments(0.0, 0.3, 3.0, 40.0, 3.0);
  const MpfEq3 m = fit_mpf_eq3(l.d_mm, l.mass, 3.0);
  ASSERT_TRUE(m.ok);
  EXPECT_LT(m.crushing, 0.003);
  EXPECT_NEAR(m.branching_merging, 0.3, 0.005);
  EXPECT_NEAR(m.boulders, 0.7, 0.005);
}

TEST(MpfEq3, SieveCurveVersionAgreesWithTheFragmentVersion) {
  std::vector<std::pair<double, double>> curve;
  for (double r = 2.2; r < 80; r *= 1.12)
    curve.emplace_back(r, mpf_eq3_model(r, 0.1, 0.4, 2.4, 60.0, 2.0));
  curve.emplace_back(200.0, 1.0);
  const MpfEq3 m = fit_mpf_eq3_curve(curve, 2.0);
  ASSERT_TRUE(m.ok) << m.reason;
  EXPECT_NEAR(m.crushing, 0.1, 0.003);
  EXPECT_NEAR(m.branching_merging, 0.4, 0.003);
  EXPECT_NEAR(m.r_max_mm, 60.0, 1.0);
}

TEST(Estimators, EveryFragmentResultCarriesThem) {
  // Fragments of one particle (volume v) and a few larger ones.
  std::vector<std::uint64_t> sizes;
  std::vector<double> vol;
  const double v = 4.0 / 3.0 * M_PI * 1.25e-13;  // a 0.1 mm particle, m³
  for (int k = 0; k < 400; ++k) {
    const std::uint64_t s = 1 + (k % 7 == 0 ? k / 7 : 0);
    sizes.push_back(s);
    vol.push_back(v * s);
  }
  sizes.push_back(20000);
  vol.push_back(v * 20000);
  const nlohmann::json a = analyze_fragments(sizes, vol, {});
  ASSERT_TRUE(a.contains("estimators"));
  const auto& e = a["estimators"];
  EXPECT_EQ(e["fines_regression"]["weighting"], "unweighted");
  EXPECT_EQ(e["fines_regression"]["weighted"]["weighting"], "inv_sqrt_ln_s");
  EXPECT_EQ(e["fines_regression"]["status"], "ok");
  EXPECT_EQ(e["crushing_slope"]["status"], "ok");
  EXPECT_TRUE(e["mpf_eq3"].contains("boulders"));
  EXPECT_NEAR(e["mpf_eq3"]["r_grain_mm"].get<double>(), 0.1, 1e-9);
  EXPECT_TRUE(e["fines_regression"].contains("passage"));
}

}  // namespace
