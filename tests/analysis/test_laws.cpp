// Law fits on exact (noise-free or lightly noisy) n(s), Swebrec recovery, the non-identifiable
// cut-off warning (Paper IV Table IV at p0 = −0.2) and mass fractions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "engine/analysis/fit_api.h"
#include "engine/analysis/laws.h"
#include "engine/analysis/swebrec.h"
#include "tests/analysis/json_walk.h"
#include "tests/analysis/synthetic.h"

namespace brisance::analysis {
namespace {

bool has_warning(const nlohmann::json& fit, const std::string& needle) {
  for (const auto& w : fit["warnings"])
    if (w.get<std::string>().find(needle) != std::string::npos) return true;
  return false;
}

// Fines only, pure power law (crushing-like, α = 2.36): the Table IV form
// ln C1 − α ln s − s/s_f cannot place s_f inside the data, and must say so.
TEST(LawFits, UnidentifiableCutoffIsWarned) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 0.05);
  nlohmann::json ns = nlohmann::json::array();
  for (int s = 1; s <= 60; s += (s < 10 ? 1 : 5)) ns.push_back({s, 1e4 * std::pow(s, -2.36) * std::exp(noise(rng))});
  FitOptions o;
  o.law = "eq3_2";
  const auto j = fit_ns_json(ns, o);
  const auto& f = j["fit"];
  ASSERT_EQ(f["status"], "ok") << f.dump();
  EXPECT_NEAR(f["alpha"].get<double>(), 2.36, 0.05);
  EXPECT_TRUE(has_warning(f, "s_f")) << f["warnings"].dump();
  EXPECT_EQ(testing::first_non_finite(j), "");
}

// Noise-free Eq. 3.2 given as n(s) points: recovered closely, every term kept.
TEST(LawFits, ExactEq32IsRecovered) {
  testing::TrueLaw law;
  nlohmann::json ns = nlohmann::json::array();
  for (double ls = 0; ls <= std::log(5e5); ls += 0.2) ns.push_back({std::exp(ls), law.n(std::exp(ls))});
  const auto f = fit_ns_json(ns, FitOptions{})["fit"];
  ASSERT_EQ(f["status"], "ok");
  EXPECT_EQ(f["selected"], "eq3_2");
  EXPECT_NEAR(f["alpha"].get<double>(), law.alpha, 1e-3);
  EXPECT_NEAR(f["s_f"].get<double>(), law.s_f, 0.01 * law.s_f);
  EXPECT_NEAR(f["s_i"].get<double>(), law.s_i, 0.01 * law.s_i);
  EXPECT_NEAR(f["s_b"].get<double>(), law.s_b, 0.01 * law.s_b);
}

// Without boulders in the data, AICc drops the boulder term and says so.
TEST(LawFits, UnsupportedBoulderTermIsDropped) {
  testing::TrueLaw law;
  law.C3 = 0;
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0, 0.03);
  nlohmann::json ns = nlohmann::json::array();
  for (double ls = 0; ls <= std::log(3e3); ls += 0.25) ns.push_back({std::exp(ls), law.n(std::exp(ls)) * std::exp(noise(rng))});
  const auto f = fit_ns_json(ns, FitOptions{})["fit"];
  ASSERT_EQ(f["status"], "ok");
  EXPECT_TRUE(f["s_b"].is_null());
  EXPECT_TRUE(has_warning(f, "boulder term not supported")) << f["warnings"].dump();
}

TEST(LawFits, MassFractionsMatchDirectSum) {
  LawSpec spec{Law::eq3_1, true, true};
  LawParams p;
  p.lnC1 = std::log(1e5);
  p.beta = 2.5;
  p.lnC2 = std::log(1e4);
  p.alpha = 5.0 / 3;
  p.s_i = 1e3;
  p.lnC3 = std::log(1e-2);
  p.s_b = 1e5;
  // Direct sum over integers of s·term(s) (an independent estimate of the integral).
  double m[3] = {0, 0, 0};
  for (double s = 1; s < 4e6; s += 1) {
    m[0] += s * 1e5 * std::pow(s, -2.5);
    m[1] += s * 1e4 * std::pow(s, -5.0 / 3) * std::exp(-s / 1e3);
    m[2] += s * 1e-2 * std::exp(-s / 1e5);
  }
  const double tot = m[0] + m[1] + m[2];
  const MassFractions mf = mass_fractions(spec, p, 0.5, 4e6);
  // The integral from 0.5 and the sum from 1 differ at small s; a few per cent of the fines.
  EXPECT_NEAR(mf.boulders, m[2] / tot, 0.01);
  EXPECT_NEAR(mf.intermediate, m[1] / tot, 0.01);
  EXPECT_NEAR(mf.fines + mf.intermediate + mf.boulders, 1.0, 1e-12);
}

// Swebrec (thesis Eqs. 1.3–1.5) written out here, so that the data do not come from the function
// under test: P = 1 / (1 + f), f = a [ln(x_max/x)/ln(x_max/x50)]^b
// + (1 − a) [(x_max/x − 1)/(x_max/x50 − 1)]^c (a = 1 for the three-parameter form), P = 1 at and
// above x_max.
double swebrec_closed_form(double x, double x50, double x_max, double b, double a = 1,
                           double c = 1) {
  if (x >= x_max) return 1.0;
  const double f = a * std::pow(std::log(x_max / x) / std::log(x_max / x50), b) +
                   (1 - a) * std::pow((x_max / x - 1) / (x_max / x50 - 1), c);
  return 1 / (1 + f);
}

const std::vector<double> kSieves = {0.063, 0.125, 0.25, 0.5,  1.0,  2.0, 4.0,
                                     8.0,   16.0,  31.5, 63.0, 100.0, 150.0};

TEST(Swebrec, CurveIsTheClosedForm) {
  SwebrecFit f;
  f.n_params = 3;
  f.x50_mm = 20;
  f.x_max_mm = 150;
  f.b = 2.2;
  for (double x : kSieves) EXPECT_NEAR(swebrec_p(f, x), swebrec_closed_form(x, 20, 150, 2.2), 1e-14) << x;
  EXPECT_NEAR(swebrec_p(f, 20), 0.5, 1e-15);  // x50 passes half the mass by definition
  f.n_params = 5;
  f.a = 0.6;
  f.c = 1.3;
  for (double x : kSieves)
    EXPECT_NEAR(swebrec_p(f, x), swebrec_closed_form(x, 20, 150, 2.2, 0.6, 1.3), 1e-14) << x;
}

TEST(Swebrec, RecoversThreeAndFiveParameterCurves) {
  std::vector<std::pair<double, double>> mpf;
  for (double x : kSieves) mpf.emplace_back(x, swebrec_closed_form(x, 20, 150, 2.2));
  const SwebrecFit f3 = fit_swebrec(mpf, 3);
  ASSERT_TRUE(f3.ok) << f3.reason;
  EXPECT_NEAR(f3.x50_mm, 20, 0.2);
  EXPECT_NEAR(f3.x_max_mm, 150, 3);
  EXPECT_NEAR(f3.b, 2.2, 0.05);
  EXPECT_GT(f3.r2, 0.9999);
  mpf.clear();
  for (double x : kSieves) mpf.emplace_back(x, swebrec_closed_form(x, 20, 150, 2.2, 0.6, 1.3));
  const SwebrecFit f5 = fit_swebrec(mpf, 5);
  ASSERT_TRUE(f5.ok) << f5.reason;
  EXPECT_GT(f5.r2, 0.999);
  EXPECT_NEAR(f5.x50_mm, 20, 1.0);
}

}  // namespace
}  // namespace brisance::analysis
