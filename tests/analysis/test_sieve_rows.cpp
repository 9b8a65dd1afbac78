// Sieve rows the fits should not trust: a non-monotone row is a warning when the fitted windows
// do not use the bins next to it, an error naming the row when a given window does, and
// --drop-row removes a row deliberately (echoed in the result).
#include <gtest/gtest.h>

#include <sstream>

#include "engine/analysis/fit_api.h"
#include "engine/analysis/sieve.h"
#include "engine/common/error.h"
#include "tests/analysis/fixtures.h"

namespace brisance::analysis {
namespace {

using namespace testing;

// E1 12 g/m with the transcription error: 47.03 % at 63 mm, 18.57 % at 80 mm.
std::string with_bad_row() {
  std::istringstream in(read_file(fixture_dir() + "/E1_12gm.csv"));
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.rfind("63,", 0) == 0) line = "63,47.03";
    if (line.rfind("80,", 0) == 0) line = "80,18.57";
    out += line + "\n";
  }
  return out;
}

int line_of(const std::string& csv, const std::string& prefix) {
  std::istringstream in(csv);
  std::string l;
  for (int n = 1; std::getline(in, l); ++n)
    if (l.rfind(prefix, 0) == 0) return n;
  return 0;
}

FitOptions no_law() {
  FitOptions o;
  o.law = "none";
  return o;
}

TEST(SieveRows, NonMonotoneRowOutsideTheWindowsIsAWarning) {
  const std::string csv = with_bad_row();
  const int row80 = line_of(csv, "80,");
  FitOptions o;  // automatic regions and the law fit
  const auto j = fit_sieve_text(csv, o);
  const auto& reg = j["regions"];
  ASSERT_EQ(reg["fine"]["status"], "ok");
  ASSERT_EQ(reg["intermediate"]["status"], "ok");
  EXPECT_LE(reg["intermediate"]["window_mm"][1].get<double>(), 50 * (1 + 1e-12));
  bool named = false;
  for (const auto& w : reg["warnings"])
    named |= w.get<std::string>().find("row " + std::to_string(row80) + " (80 mm") != std::string::npos;
  EXPECT_TRUE(named) << reg["warnings"].dump();
  ASSERT_EQ(j["sieve"]["non_monotone_rows"].size(), 1u);
  EXPECT_EQ(j["sieve"]["non_monotone_rows"][0]["row"], row80);
  // The bins 50–63, 63–80 (dropped: no increase) and 80–100 mm touch the rows: flagged, never fitted.
  int flagged = 0;
  for (const auto& b : j["n_s_bins"])
    if (b.contains("suspect_row")) ++flagged;
  EXPECT_EQ(flagged, 2);
  EXPECT_EQ(j["fit"]["status"], "ok") << j["fit"].dump();
}

TEST(SieveRows, NonMonotoneRowInsideAGivenWindowIsAnErrorNamingTheRow) {
  const std::string csv = with_bad_row();
  FitOptions o = no_law();
  o.fine_mm = {{0, 1}};
  o.inter_mm = {{1, 100}};
  try {
    fit_sieve_text(csv, o);
    FAIL() << "a window through the non-monotone row was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "row " + std::to_string(line_of(csv, "80,")) + "/mpf_percent");
    const std::string m = e.what();
    EXPECT_NE(m.find("intermediate window [1, 100]"), std::string::npos) << m;
    EXPECT_NE(m.find("--drop-row 80"), std::string::npos) << m;
  }
  // A window that ends below the row is fine.
  o.inter_mm = {{1, 20}};
  EXPECT_EQ(fit_sieve_text(csv, o)["regions"]["intermediate"]["status"], "ok");
}

TEST(SieveRows, DropRowRemovesItAndIsEchoed) {
  const std::string csv = with_bad_row();
  FitOptions o = no_law();
  o.drop_rows_mm = {80};
  o.fine_mm = {{0, 1}};
  o.inter_mm = {{1, 125}};  // legal now: the table is monotone without the 80 mm row
  const auto j = fit_sieve_text(csv, o);
  ASSERT_EQ(j["sieve"]["dropped_rows"].size(), 1u);
  EXPECT_EQ(j["sieve"]["dropped_rows"][0]["mesh_mm"], 80.0);
  EXPECT_EQ(j["sieve"]["dropped_rows"][0]["mpf_percent"], 18.57);
  EXPECT_EQ(j["sieve"]["dropped_rows"][0]["row"], line_of(csv, "80,"));
  EXPECT_TRUE(j["sieve"]["non_monotone_rows"].empty());
  EXPECT_EQ(j["sieve"]["n_meshes"], 24);
  for (const auto& m : j["mpf"]) EXPECT_NE(m[0].get<double>(), 80.0);
}

TEST(SieveRows, DropRowOfAMissingMeshNamesTheNearest) {
  FitOptions o = no_law();
  o.drop_rows_mm = {81};
  try {
    fit_sieve_text(with_bad_row(), o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "drop_row");
    EXPECT_NE(std::string(e.what()).find("nearest 80 mm"), std::string::npos) << e.what();
  }
  o.drop_rows_mm = {0.04, 0.1, 0.25, 0.5, 1, 2, 3.15, 4, 5, 6.3, 8, 10, 12.5, 14, 16, 18, 20, 25,
                    31.5, 40, 50, 63, 80, 100};
  EXPECT_THROW(fit_sieve_text(with_bad_row(), o), InputError);  // one row left
}

}  // namespace
}  // namespace brisance::analysis
