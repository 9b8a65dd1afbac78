// The Trivino–Mohanty borehole pressure history against an independent evaluation.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/common/error.h"
#include "engine/loads/trivino_mohanty.h"

namespace brisance {
namespace {

// Reference values of P(t)/P_peak for the DESIGN §3.6 defaults, evaluated independently with
// Python's decimal module at 50 digits (n = round(419.696) = 420):
//   t_u = 68.835952 µs, t_d = 0.58960863 µs, t_max = 1.0079876 µs, P_max/P_peak = 0.99979394.
struct Sample {
  double t_s, p_rel;
};
constexpr Sample kReference[] = {
    {0.0, 9.9970473767398992e-07}, {0.2e-6, 0.30139649185714417}, {0.5e-6, 0.97018691558055627},
    {1e-6, 0.99979359137695309},   {2e-6, 0.99831167139616352},   {10e-6, 0.92753514040721359},
    {50e-6, 0.12569864928072648},
};

TEST(TrivinoMohanty, DerivedParametersOfTheDefaults) {
  const TrivinoMohanty tm;
  EXPECT_EQ(tm.n(), 420);
  EXPECT_NEAR(tm.b_d_per_s(), std::sqrt(2.0) / 2 * std::exp(0.5) * 25e3, 1e-9);
  EXPECT_NEAR(tm.b_u_per_s(), tm.b_d_per_s() / 2, 1e-9);
  EXPECT_NEAR(tm.t_u_s(), 68.835952076842176e-6, 1e-15);
  EXPECT_NEAR(tm.t_d_s(), 0.58960862540342502e-6, 1e-16);
}

TEST(TrivinoMohanty, MatchesIndependentEvaluationAtSeveralTimes) {
  TrivinoMohantyParameters prm;
  prm.P_peak_Pa = 85e6;
  const TrivinoMohanty tm(prm);
  for (const Sample& s : kReference)
    EXPECT_NEAR(tm.pressure_Pa(s.t_s) / prm.P_peak_Pa, s.p_rel, 1e-9 * s.p_rel + 1e-15)
        << "t = " << s.t_s;
}

TEST(TrivinoMohanty, Alpha1IsTheRelativeValueAtTimeZero) {
  // P(0) = α1 · exp(−(b_d t_d)²) P_peak: α1 up to the decay factor, which is 1 − 3e-4 here.
  for (double alpha1 : {1e-6, 1e-4}) {
    TrivinoMohantyParameters prm;
    prm.alpha1 = alpha1;
    const TrivinoMohanty tm(prm);
    const double decay = std::exp(-std::pow(tm.b_d_per_s() * tm.t_d_s(), 2));
    EXPECT_NEAR(tm.pressure_Pa(0) / prm.P_peak_Pa, alpha1 * decay, 1e-9 * alpha1);
    EXPECT_NEAR(tm.pressure_Pa(0) / prm.P_peak_Pa / alpha1, 1.0, 1e-3);
  }
}

TEST(TrivinoMohanty, Alpha2IsTheRelativeErrorAtTd) {
  // At t_d the decay term is 1 and the rise term is exactly 1 − α2.
  for (double alpha2 : {1e-2, 5e-2}) {
    TrivinoMohantyParameters prm;
    prm.alpha2 = alpha2;
    const TrivinoMohanty tm(prm);
    EXPECT_NEAR(tm.pressure_Pa(tm.t_d_s()) / prm.P_peak_Pa, 1 - alpha2, 1e-12);
  }
}

TEST(TrivinoMohanty, PeakIsPpeakWithinAlpha2AtAboutOneMicrosecond) {
  TrivinoMohantyParameters prm;
  prm.P_peak_Pa = 166e6;
  const TrivinoMohanty tm(prm);
  EXPECT_NEAR(tm.peak_time_s(), 1.0079875838931432e-6, 1e-12);
  EXPECT_NEAR(tm.peak_pressure_Pa() / prm.P_peak_Pa, 0.99979393543893103, 1e-10);
  EXPECT_LE(tm.peak_pressure_Pa(), prm.P_peak_Pa);
  EXPECT_GE(tm.peak_pressure_Pa(), (1 - prm.alpha2) * prm.P_peak_Pa);
  // No sample of a fine grid exceeds the reported maximum; the shape rises before it and
  // falls after it.
  double prev = -1;
  for (int k = 0; k <= 20000; ++k) {
    const double t = k * 1e-10;  // 0 … 2 µs
    const double p = tm.pressure_Pa(t);
    EXPECT_LE(p, tm.peak_pressure_Pa() * (1 + 1e-14)) << t;
    if (t < tm.peak_time_s() - 1e-10) {
      EXPECT_GT(p, prev) << t;
    } else if (t > tm.peak_time_s() + 1e-10) {
      EXPECT_LT(p, prev) << t;
    }
    prev = p;
  }
  for (double t = 2e-6; t < 200e-6; t += 1e-6) {
    const double p = tm.pressure_Pa(t);
    EXPECT_LE(p, prev) << t;
    prev = p;
  }
}

TEST(TrivinoMohanty, DecaysLikeTheGaussianOfWidthOneOverBd) {
  const TrivinoMohanty tm;
  const double t = tm.t_d_s() + 1 / tm.b_d_per_s();  // ≈ 34.9 µs, the rise term still ≈ 1
  EXPECT_NEAR(tm.pressure_Pa(t) / tm.parameters().P_peak_Pa, std::exp(-1.0), 1e-6);
  EXPECT_EQ(tm.pressure_Pa(-1e-9), 0.0);
  EXPECT_LT(tm.pressure_Pa(2.2 * tm.t_u_s()), 1e-30);  // the flat top has collapsed
}

TEST(TrivinoMohanty, LowerRiseRateGivesLaterPeak) {
  TrivinoMohantyParameters gentle;  // the listing's commented "rise time 7.85 µs" choice
  gentle.m_u_per_s = 5e5;
  gentle.m_d_per_s = 20e3;
  const TrivinoMohanty a, b(gentle);
  EXPECT_GT(b.peak_time_s(), 3 * a.peak_time_s());
}

TEST(TrivinoMohanty, RejectsOutOfRangeParametersNamingTheField) {
  auto field_of = [](TrivinoMohantyParameters p) {
    try {
      TrivinoMohanty tm(p);
    } catch (const InputError& e) {
      return e.pointer();
    }
    return std::string("no error");
  };
  TrivinoMohantyParameters p;
  p.alpha1 = 0;
  EXPECT_EQ(field_of(p), "/load/alpha1");
  p = {};
  p.alpha2 = 1.5;
  EXPECT_EQ(field_of(p), "/load/alpha2");
  p = {};
  p.m_d_per_s = -1;
  EXPECT_EQ(field_of(p), "/load/m_d_per_s");
  p = {};
  p.P_peak_Pa = NAN;
  EXPECT_EQ(field_of(p), "/load/P_peak_Pa");
}

TEST(RectangularPulse, IsPpeakForItsDurationOnly) {
  const RectangularPulse pulse(35e6, 1e-6);
  EXPECT_EQ(pulse.pressure_Pa(-1e-12), 0.0);
  EXPECT_EQ(pulse.pressure_Pa(0), 35e6);
  EXPECT_EQ(pulse.pressure_Pa(0.999e-6), 35e6);
  EXPECT_EQ(pulse.pressure_Pa(1e-6), 0.0);
  EXPECT_THROW(RectangularPulse(35e6, 0), InputError);
}

}  // namespace
}  // namespace brisance
