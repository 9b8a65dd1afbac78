// Every sieve data set of /work/shared/data (copied into tests/fixtures/sieve): with the given
// windows the region slopes match alpha_reproduced within 0.002 with the same point counts, and
// the Napier-Munn F statistics match expected_significance.csv within 5 %.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "engine/analysis/fit_api.h"
#include "engine/analysis/regions.h"
#include "engine/analysis/sieve.h"
#include "tests/analysis/fixtures.h"

namespace brisance::analysis {
namespace {

using namespace testing;

TEST(SieveFixtures, RegionSlopesAndPointCountsMatchReproducedValues) {
  const auto rows = read_table(fixture_dir() + "/expected_regressions.csv");
  ASSERT_EQ(rows.size(), 32u);  // 16 data sets × 2 regions
  for (const auto& r : rows) {
    const std::string id = r.at("id");
    SCOPED_TRACE(id + " " + r.at("region"));
    const Region g = region_of_row(r);
    ASSERT_TRUE(g.ok) << g.reason;
    EXPECT_EQ(g.points.size(), std::stoul(r.at("n_points")));
    EXPECT_NEAR(g.line.slope, std::stod(r.at("alpha_reproduced")), 0.002);
    EXPECT_NEAR(g.line.slope_err, std::stod(r.at("alpha_err_reproduced")), 0.0015);
    std::cout << id << " " << r.at("region") << ": slope " << g.line.slope << " (paper "
              << r.at("alpha_paper") << ", reproduced " << r.at("alpha_reproduced") << "), n "
              << g.points.size() << "\n";
  }
}

TEST(SieveFixtures, SignificanceTestsMatchExpected) {
  const auto rows = read_table(fixture_dir() + "/expected_significance.csv");
  ASSERT_EQ(rows.size(), 16u);
  for (const auto& r : rows) {
    const std::string id = r.at("id");
    SCOPED_TRACE(id);
    FitOptions o;
    o.fine_mm = parse_bracket(r.at("fine_window"));
    o.inter_mm = parse_bracket(r.at("inter_window"));
    o.x_min_mm = x_min_override(id);
    o.law = "none";
    const auto j = fit_sieve_text(read_file(fixture_dir() + "/" + id + ".csv"), o);
    const auto& reg = j["regions"];
    const auto& c = reg["comparison"];
    ASSERT_EQ(c["status"], "ok") << c.dump();
    // Point counts: Table D's, except where expected_regressions.csv has the same window with
    // its own (reproduced) count — E6 6 g/m [3.15, 25]: Table D says 12, the bins give 11.
    for (const auto& [region, col, win] :
         {std::tuple{"fine", "n_fine_paper", *o.fine_mm}, {"intermediate", "n_inter_paper", *o.inter_mm}}) {
      int want = std::stoi(r.at(col));
      for (const auto& e : read_table(fixture_dir() + "/expected_regressions.csv"))
        if (e.at("id") == id && std::stod(e.at("window_lo_mm")) == win.first &&
            std::stod(e.at("window_hi_mm")) == win.second)
          want = std::stoi(e.at("n_points"));
      EXPECT_EQ(reg[region]["n_points"].get<int>(), want) << region;
    }
    for (const auto& [ours, expected] :
         {std::pair{"F_resvar", "F_resvar_ours"}, {"F_grad", "F_grad_ours"}, {"F_int", "F_int_ours"}}) {
      const double want = std::stod(r.at(expected));
      EXPECT_NEAR(c[ours].get<double>(), want, 0.05 * want) << ours;
    }
    // The intercept p-value is listed too: same F distribution, so it must agree closely.
    const double p_want = std::stod(r.at("p_int_ours"));
    EXPECT_NEAR(c["p_int"].get<double>(), p_want, 0.1 * p_want);
  }
}

// Momentum-trap sets (E1, E6 in index.csv) have branching-merging fines: Eq. 3.2 must win.
TEST(SieveFixtures, MomentumTrapSetsSelectEq32) {
  for (const auto& r : read_table(fixture_dir() + "/index.csv")) {
    if (r.at("confinement") != "momentum trap") continue;
    const std::string id = r.at("id");
    const auto j = fit_sieve_text(read_file(fixture_dir() + "/" + id + ".csv"), FitOptions{});
    EXPECT_EQ(j["fit"]["status"], "ok") << id;
    EXPECT_EQ(j["fit"]["selected"], "eq3_2") << id << ": " << j["fit"].value("variant", "");
    std::cout << id << ": " << j["fit"].value("variant", "") << "\n";
  }
}

// Automatic regions: every set gives two regions of ≥ 3 points, ordered, with a significant
// break; the report prints them next to the given windows.
TEST(SieveFixtures, AutomaticRegionsAreFoundForEverySet) {
  const auto rows = read_table(fixture_dir() + "/expected_regressions.csv");
  for (std::size_t i = 0; i + 1 < rows.size(); i += 2) {
    const std::string id = rows[i].at("id");
    FitOptions o;
    o.x_min_mm = x_min_override(id);
    o.law = "none";
    const auto reg = fit_sieve_text(read_file(fixture_dir() + "/" + id + ".csv"), o)["regions"];
    ASSERT_EQ(reg["method"], "auto");
    ASSERT_EQ(reg["fine"]["status"], "ok") << id;
    ASSERT_EQ(reg["intermediate"]["status"], "ok") << id;
    EXPECT_LE(reg["fine"]["window_mm"][1].get<double>(),
              reg["intermediate"]["window_mm"][0].get<double>() * (1 + 1e-12));
    EXPECT_LT(reg["break_p"].get<double>(), 0.05) << id;
    std::cout << id << " auto: fine " << reg["fine"]["window_mm"].dump() << " slope "
              << reg["fine"]["slope"] << ", intermediate " << reg["intermediate"]["window_mm"].dump()
              << " slope " << reg["intermediate"]["slope"] << ", break p " << reg["break_p"] << "\n";
  }
}

// The thesis's ln C is ours + ln(1e5) (data README); Table II prints E5 0.444 fine ln C = 6.80.
TEST(SieveFixtures, LnCConventionMatchesTableII) {
  FitOptions o;
  o.fine_mm = {{0, 0.5}};
  o.inter_mm = {{0.5, 203.2}};
  o.law = "none";
  const auto reg = fit_sieve_text(read_file(fixture_dir() + "/E5_0.444kgm3.csv"), o)["regions"];
  EXPECT_NEAR(reg["fine"]["lnC"].get<double>() + std::log(1e5), 6.80, 0.01);
  EXPECT_NEAR(reg["fine"]["lnC_err"].get<double>(), 0.19, 0.01);
  EXPECT_NEAR(reg["intermediate"]["lnC"].get<double>() + std::log(1e5), 5.49, 0.01);
}

}  // namespace
}  // namespace brisance::analysis
