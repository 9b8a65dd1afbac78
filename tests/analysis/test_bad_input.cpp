// Bad sieve input → InputError naming the row (and field); failed fits → status + reason,
// never NaN in the JSON.
#include <gtest/gtest.h>

#include <string>

#include "engine/analysis/fit_api.h"
#include "engine/common/error.h"
#include "tests/analysis/fixtures.h"
#include "tests/analysis/json_walk.h"

namespace brisance::analysis {
namespace {

// Returns "pointer | message" of the InputError, or "" when none was thrown.
std::string error_of(const std::string& csv) {
  try {
    fit_sieve_text(csv, FitOptions{});
  } catch (const InputError& e) {
    return e.pointer() + " | " + e.what();
  }
  return "";
}

TEST(BadSieveInput, EmptyFile) {
  EXPECT_NE(error_of("").find("no data rows"), std::string::npos);
  EXPECT_NE(error_of("mesh_mm,mpf_percent\n").find("no data rows"), std::string::npos);
}

TEST(BadSieveInput, OneRow) {
  const auto e = error_of("mesh_mm,mpf_percent\n0.5,10\n");
  EXPECT_NE(e.find("row 2"), std::string::npos) << e;
  EXPECT_NE(e.find("only one data row"), std::string::npos) << e;
}

// A decreasing MPF is refused only where a window uses it (test_sieve_rows.cpp has the rest).
TEST(BadSieveInput, MpfDecreasingWithMeshInsideAWindow) {
  const std::string csv = "mesh_mm,mpf_percent\n0.1,5\n0.2,10\n0.4,8\n1,20\n2,40\n4,100\n";
  EXPECT_EQ(error_of(csv), "");
  FitOptions o;
  o.fine_mm = {{0, 0.2}};
  o.inter_mm = {{0.2, 4}};
  try {
    fit_sieve_text(csv, o);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "row 4/mpf_percent");
    EXPECT_NE(std::string(e.what()).find("cannot decrease"), std::string::npos) << e.what();
  }
}

TEST(BadSieveInput, NegativeValues) {
  auto e = error_of("mesh_mm,mpf_percent\n0.1,5\n0.2,-1\n");
  EXPECT_EQ(e.substr(0, e.find(" |")), "row 3/mpf_percent") << e;
  e = error_of("mesh_mm,mpf_percent\n-0.1,5\n0.2,10\n");
  EXPECT_EQ(e.substr(0, e.find(" |")), "row 2/mesh_mm") << e;
}

TEST(BadSieveInput, NaNAndGarbage) {
  for (const char* bad : {"nan", "inf", "abc", "1.5x", ""}) {
    const auto e = error_of(std::string("mesh_mm,mpf_percent\n0.1,5\n0.2,") + bad + "\n0.4,100\n");
    EXPECT_EQ(e.substr(0, e.find(" |")), "row 3/mpf_percent") << bad << ": " << e;
  }
  const auto e = error_of("mesh_mm,mpf_percent\nNaN,5\n0.2,10\n");
  EXPECT_EQ(e.substr(0, e.find(" |")), "row 2/mesh_mm") << e;
}

TEST(BadSieveInput, UnsortedMeshes) {
  const auto e = error_of("mesh_mm,mpf_percent\n0.1,5\n0.4,10\n0.2,12\n1,100\n");
  EXPECT_EQ(e.substr(0, e.find(" |")), "row 4/mesh_mm") << e;
  EXPECT_NE(e.find("ascending"), std::string::npos) << e;
  // A repeated mesh is not ascending either.
  EXPECT_EQ(error_of("mesh_mm,mpf_percent\n0.1,5\n0.1,10\n").substr(0, 12), "row 3/mesh_m");
}

TEST(BadSieveInput, MpfAbove100) {
  const auto e = error_of("mesh_mm,mpf_percent\n0.1,5\n0.2,100.5\n");
  EXPECT_EQ(e.substr(0, e.find(" |")), "row 3/mpf_percent") << e;
  EXPECT_NE(e.find("0–100"), std::string::npos) << e;
}

TEST(BadSieveInput, WrongHeaderOrFieldCount) {
  EXPECT_EQ(error_of("size,pass\n0.1,5\n0.2,10\n").substr(0, 6), "row 1 ");
  EXPECT_EQ(error_of("mesh_mm,mpf_percent\n0.1,5,7\n0.2,10\n").substr(0, 6), "row 2 ");
  EXPECT_EQ(error_of("mesh_mm,mpf_percent\n0.1\n0.2,10\n").substr(0, 6), "row 2/");
}

TEST(BadSieveInput, HeaderOptionalCrlfAndCommentsAccepted) {
  EXPECT_EQ(error_of("# sieve\r\n0.1,5\r\n0.2,10\r\n0.4,30\r\n1,60\r\n2,100\r\n"), "");
}

TEST(BadSieveInput, WindowOptions) {
  const std::string csv = testing::read_file(testing::fixture_dir() + "/E1_12gm.csv");
  FitOptions o;
  o.fine_mm = {{0, 1}};
  o.inter_mm = {{5, 2}};
  EXPECT_THROW(fit_sieve_text(csv, o), InputError);  // LO > HI
  FitOptions law;
  law.law = "eq9";
  EXPECT_THROW(fit_sieve_text(csv, law), InputError);
  FitOptions xm;
  xm.x_min_mm = 1e6;
  EXPECT_THROW(fit_sieve_text(csv, xm), InputError);
  for (int n : {0, 4}) {
    FitOptions r;
    r.regions = n;
    EXPECT_THROW(fit_sieve_text(csv, r), InputError) << n;
  }
  FitOptions one;
  one.regions = 1;
  one.inter_mm = {{1, 20}};
  EXPECT_THROW(fit_sieve_text(csv, one), InputError);  // one region has no intermediate
}

// Too few points for any law: a status and a reason, regions that failed say why, no NaN.
TEST(FailedFit, HasStatusAndReasonAndNoNaN) {
  const auto j = fit_sieve_text("mesh_mm,mpf_percent\n0.1,5\n0.2,30\n0.4,100\n", FitOptions{});
  EXPECT_EQ(j["fit"]["status"], "failed");
  EXPECT_FALSE(j["fit"]["reason"].get<std::string>().empty());
  EXPECT_EQ(j["regions"]["fine"]["status"], "failed");
  EXPECT_EQ(j["regions"]["comparison"]["status"], "failed");
  EXPECT_EQ(testing::first_non_finite(j), "");
}

// Degenerate but legal data (a perfect power law: zero residual variance) must not leak
// infinities into the comparison.
TEST(FailedFit, PerfectLinesGiveNullsNotInfinity) {
  std::string csv = "mesh_mm,mpf_percent\n";
  // MPF ∝ x gives n ∝ s^{-5/3} exactly.
  for (double x : {0.1, 0.2, 0.4, 0.8, 1.6, 3.2, 6.4, 12.8}) csv += std::to_string(x) + "," + std::to_string(x / 12.8 * 100) + "\n";
  FitOptions o;
  o.fine_mm = {{0.1, 0.8}};
  o.inter_mm = {{0.8, 12.8}};
  const auto j = fit_sieve_text(csv, o);
  EXPECT_EQ(testing::first_non_finite(j), "");
  EXPECT_EQ(j["regions"]["fine"]["status"], "ok");
  EXPECT_NEAR(j["regions"]["fine"]["slope"].get<double>(), -5.0 / 3, 1e-9);
}

TEST(FailedFit, EveryFixtureResultIsFinite) {
  for (const auto& r : testing::read_table(testing::fixture_dir() + "/index.csv")) {
    FitOptions o;
    o.x_min_mm = testing::x_min_override(r.at("id"));
    const auto j = fit_sieve_text(testing::read_file(testing::fixture_dir() + "/" + r.at("id") + ".csv"), o);
    EXPECT_EQ(testing::first_non_finite(j), "") << r.at("id");
  }
}

}  // namespace
}  // namespace brisance::analysis
