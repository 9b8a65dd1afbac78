// Law selection by AICc with parsimony ("model no more than the data need"): the rule on
// constructed candidate lists whose answer follows from its statement, and the AICc of a fit
// recomputed here from its reported parameters and the closed form of the law.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/analysis/fit_api.h"
#include "engine/analysis/model_selection.h"

namespace brisance::analysis {
namespace {

SelectionCandidate fit(double aicc, int n_params, bool admissible = true, bool converged = true) {
  return {aicc, n_params, admissible, converged};
}

TEST(ModelSelection, FewestParametersWithinTwoOfTheLowestAicc) {
  // Lowest: the 7-parameter fit (−103); the 5-parameter one is within 2 (−101.5), the
  // 3-parameter one is not (−100): the 5-parameter fit.
  EXPECT_EQ(select_variant({fit(-103, 7), fit(-101.5, 5), fit(-100, 3)}), 1);
  // The 3-parameter fit within 2 of the lowest (5 parameters, −101.9): it wins.
  EXPECT_EQ(select_variant({fit(-101, 7), fit(-101.9, 5), fit(-100, 3)}), 2);
  // Exactly 2 counts as within.
  EXPECT_EQ(select_variant({fit(-101, 5), fit(-99, 3)}), 1);
  // A simpler fit more than 2 worse does not.
  EXPECT_EQ(select_variant({fit(-101, 5), fit(-98.9, 3)}), 0);
  // Order does not matter.
  EXPECT_EQ(select_variant({fit(-100, 3), fit(-101.5, 5), fit(-103, 7)}), 1);
  // A lone candidate is selected.
  EXPECT_EQ(select_variant({fit(-10, 7)}), 0);
}

TEST(ModelSelection, OnlyAdmissibleAndPreferablyConvergedFitsCount) {
  // The inadmissible fit is ignored even though it is far better.
  EXPECT_EQ(select_variant({fit(-200, 7, false), fit(-100, 5), fit(-90, 3)}), 1);
  // ... and it does not set the reference the others are compared with: −99 is within 2 of
  // −100, not of −200.
  EXPECT_EQ(select_variant({fit(-200, 7, false), fit(-100, 5), fit(-99, 3)}), 2);
  // A converged fit beats a better unconverged one.
  EXPECT_EQ(select_variant({fit(-120, 5, true, false), fit(-100, 7)}), 1);
  // When none converged, the rule runs over all admissible fits.
  EXPECT_EQ(select_variant({fit(-103, 5, true, false), fit(-100, 3, true, false)}), 0);
  EXPECT_EQ(select_variant({fit(-101.5, 5, true, false), fit(-100, 3, true, false)}), 1);
  // Nothing admissible: no selection.
  EXPECT_EQ(select_variant({fit(-100, 5, false), fit(-90, 3, false)}), -1);
  EXPECT_EQ(select_variant({}), -1);
}

// Eq. 3.2's fines term alone, n = C1 s^−α e^(−s/s_f), with a fixed ±4 % pseudo-noise: the fit of
// that variant reports an AICc that must equal N ln(WSSR/N) + 2K + 2K(K+1)/(N − K − 1) with
// K = 3 parameters + the residual variance, WSSR from the reported parameters and the closed form.
TEST(ModelSelection, ReportedAiccIsTheSmallSampleCriterion) {
  nlohmann::json ns = nlohmann::json::array();
  const int N = 25;
  std::vector<double> s(N), n(N);
  for (int k = 0; k < N; ++k) {
    s[k] = std::exp(std::log(3e3) * k / (N - 1));
    n[k] = 1e5 * std::pow(s[k], -5.0 / 3) * std::exp(-s[k] / 300.0) *
           std::exp(0.04 * std::sin(2.39996 * k * k + 0.3 * k));
    ns.push_back({s[k], n[k]});
  }
  FitOptions o;
  o.law = "eq3_2";
  const nlohmann::json f = fit_ns_json(ns, o)["fit"];
  ASSERT_EQ(f["status"], "ok") << f.dump();
  // The generating variant wins: every richer one is more than 2 worse or not identified.
  ASSERT_EQ(f["variant"], "eq3_2:fines") << f.dump();
  ASSERT_EQ(f["n_points"], N);
  const double lnC1 = f["lnC1"].get<double>(), alpha = f["alpha"].get<double>(),
               s_f = f["s_f"].get<double>();
  double wssr = 0;
  for (int k = 0; k < N; ++k) {
    const double r = lnC1 - alpha * std::log(s[k]) - s[k] / s_f - std::log(n[k]);
    wssr += r * r;
  }
  const double K = 3 + 1;
  const double aicc = N * std::log(wssr / N) + 2 * K + 2 * K * (K + 1) / (N - K - 1);
  EXPECT_NEAR(f["aicc"].get<double>(), aicc, 1e-6 * std::abs(aicc));
  EXPECT_NEAR(alpha, 5.0 / 3, 0.05);
  EXPECT_NEAR(s_f, 300, 60);
}

}  // namespace
}  // namespace brisance::analysis
