// The region slopes of the 16 sieving data sets against the values printed in the thesis
// (Paper IV Table II / thesis Appendix B, `alpha_paper` in expected_regressions.csv) — not the
// independent reproduction the other sieve tests use. The printed values are rounded, E5's fines
// come from unrounded source data, and E1 6 g/m's printed row is a copy of E7 20 g/m's, so the
// agreement is stated as measured: within 0.011 for every region, 0.023 for E1 6 g/m.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "tests/analysis/fixtures.h"

namespace brisance::analysis {
namespace {

using namespace testing;

TEST(SievePublished, RegionSlopesAgreeWithThePrintedValues) {
  const auto rows = read_table(fixture_dir() + "/expected_regressions.csv");
  ASSERT_EQ(rows.size(), 32u);
  double worst = 0;
  for (const auto& r : rows) {
    const std::string id = r.at("id");
    SCOPED_TRACE(id + " " + r.at("region"));
    const Region g = region_of_row(r);
    ASSERT_TRUE(g.ok) << g.reason;
    const double printed = std::stod(r.at("alpha_paper"));
    const double tolerance = id == "E1_6gm" ? 0.023 : 0.011;
    EXPECT_NEAR(g.line.slope, printed, tolerance);
    if (id != "E1_6gm") worst = std::max(worst, std::abs(g.line.slope - printed));
  }
  std::cout << "largest |slope − printed| outside E1 6 g/m: " << worst << "\n";
}

}  // namespace
}  // namespace brisance::analysis
