// Automatic regions of sieving data by the thesis's criteria: the dev sets against the published
// exponents, a leave-one-out choice of the criteria, synthetic tables with breaks at known sizes,
// and synthetic held-out sets of realistic shape.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "engine/analysis/fit_api.h"
#include "engine/analysis/regions.h"
#include "engine/analysis/sieve.h"
#include "tests/analysis/dev_sets.h"
#include "tests/analysis/synthetic_sieve.h"

namespace brisance::analysis {
namespace {

using namespace testing;

NsData ns_of(const SyntheticSieve& t) {
  std::vector<SieveRow> rows;
  int line = 2;
  for (const auto& [x, f] : t.rows) rows.push_back({x, f, line++});
  return sieve_to_ns(rows, std::nullopt);
}

// The table of the engine/analysis README: automatic against published windows and slopes.
TEST(RegionDetect, DevSetsLandOnThePublishedExponents) {
  const auto sets = load_dev_sets();
  ASSERT_EQ(sets.size(), 16u);
  int total = 0;
  std::printf("| set | auto fine (mm) | slope | published | Δ | auto intermediate (mm) | slope | "
              "published | Δ |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& s : sets) {
    const RegionAnalysis ra = auto_regions(s.data, DetectOptions{});
    ASSERT_TRUE(ra.fine.ok && ra.intermediate.ok) << s.id;
    total += hits(s, ra);
    auto cell = [](const Region& r, const PublishedRegion& p) {
      char b[160];
      std::snprintf(b, sizeof b, "%g–%g | %.3f | %g–%g: %.3f | %+.3f%s", r.window.first,
                    r.window.second, r.line.slope, p.window_mm.first, p.window_mm.second,
                    p.slope_reproduced, r.line.slope - p.slope_reproduced,
                    std::abs(r.line.slope - p.slope_reproduced) < 0.05 ? "" : " ✗");
      return std::string(b);
    };
    std::printf("| %s | %s | %s |\n", s.id.c_str(), cell(ra.fine, s.lower).c_str(),
                cell(ra.intermediate, s.upper).c_str());
  }
  std::printf("within 0.05: %d of 32 regions (%.1f %%)\n", total, 100.0 * total / 32);
  EXPECT_GE(total, 28) << "the automatic regions moved away from the published exponents";
}

// Leave-one-out: for each set, the criteria are chosen on the other 15 (most regions within
// 0.05; ties go to the thesis's own values: 5 %, 3 points, Table E), then applied to it.
TEST(RegionDetect, LeaveOneOutChoiceOfCriteria) {
  const auto sets = load_dev_sets();
  std::vector<DetectOptions> grid;
  for (double alpha : {0.05, 0.01, 0.1})
    for (std::size_t min_points : {3u, 4u})
      for (bool table_e : {true, false}) {
        DetectOptions o;
        o.alpha = alpha;
        o.min_points = min_points;
        if (!table_e) o.table_e_mm.reset();
        grid.push_back(o);
      }
  std::vector<std::vector<int>> h(grid.size(), std::vector<int>(sets.size()));
  for (std::size_t g = 0; g < grid.size(); ++g)
    for (std::size_t i = 0; i < sets.size(); ++i) h[g][i] = hits(sets[i], auto_regions(sets[i].data, grid[g]));
  int loo = 0;
  std::map<std::size_t, int> chosen;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    std::size_t best = 0;
    int best_score = -1;
    for (std::size_t g = 0; g < grid.size(); ++g) {
      int score = 0;
      for (std::size_t j = 0; j < sets.size(); ++j)
        if (j != i) score += h[g][j];
      if (score > best_score) {  // strict: the first (the thesis's values) wins ties
        best_score = score;
        best = g;
      }
    }
    loo += h[best][i];
    ++chosen[best];
  }
  int in_sample = 0;
  for (std::size_t i = 0; i < sets.size(); ++i) in_sample += h[0][i];
  for (const auto& [g, n] : chosen)
    std::printf("criteria alpha %.2f, min points %zu, Table E %s: chosen in %d of 16 folds\n",
                grid[g].alpha, grid[g].min_points, grid[g].table_e_mm ? "on" : "off", n);
  std::printf("leave-one-out: %d of 32 regions within 0.05 (thesis criteria on all sets: %d)\n",
              loo, in_sample);
  EXPECT_GE(loo, 26);
  EXPECT_GE(loo, in_sample - 3) << "the criteria depend on single sets";
}

// Breaks at known sizes, 5 noisy tables each: the detected break lies at an edge of the bin
// holding the true break in at least `min_found` of them, and over all tables ≥ 75 % of the
// exponents come back within 0.05 (the true windows give about 80 % at this noise).
struct KnownBreak {
  double break_mm, fine_exp, inter_exp, offset;  // offset 1: a kink
  int min_found;
};

void expect_known_breaks(const std::vector<KnownBreak>& cases, const DetectOptions& criteria) {
  int slope_hits = 0, regions = 0;
  for (const KnownBreak& c : cases) {
    int found_at_break = 0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      SieveSpec sp;
      sp.mesh_mm = geometric_mesh(0.02, 250, std::sqrt(2.0));
      sp.break_mm = c.break_mm;
      sp.fine_exponent = c.fine_exp;
      sp.inter_exponent = c.inter_exp;
      sp.offset = c.offset;
      sp.cutoff_mm = 150;
      sp.boulder_fraction = 0.4;
      sp.sample_mass_g = 3e4;
      sp.weighing_sd = 0.03;
      const auto t = make_sieve(sp, seed);
      const RegionAnalysis ra = auto_regions(ns_of(t), criteria);
      ASSERT_TRUE(ra.detection && ra.detection->ok);
      const double found = ra.detection->candidates[ra.detection->chosen].break_mm;
      double lo = 0, hi = 0;  // edges of the bin holding the true break
      for (std::size_t j = 1; j < sp.mesh_mm.size(); ++j)
        if (sp.mesh_mm[j - 1] <= c.break_mm && c.break_mm <= sp.mesh_mm[j]) {
          lo = sp.mesh_mm[j - 1];
          hi = sp.mesh_mm[j];
        }
      const bool at_break = found >= lo * (1 - 1e-9) && found <= hi * (1 + 1e-9);
      const double d1 = ra.fine.line.slope + c.fine_exp;
      const double d2 = ra.intermediate.line.slope + c.inter_exp;
      std::printf("break %.2f mm (%s) seed %llu: found %.3g mm, Δ fine %+.3f, Δ intermediate %+.3f\n",
                  c.break_mm, c.offset < 1 ? "offset" : "kink",
                  static_cast<unsigned long long>(seed), found, d1, d2);
      found_at_break += at_break;
      slope_hits += (std::abs(d1) < 0.05) + (std::abs(d2) < 0.05);
      regions += 2;
    }
    EXPECT_GE(found_at_break, c.min_found)
        << "break at " << c.break_mm << " mm: found in " << found_at_break << " of 5 noisy tables";
  }
  EXPECT_GE(slope_hits, 0.75 * regions) << slope_hits << " of " << regions << " exponents within 0.05";
}

TEST(RegionDetect, SyntheticBreaksAtKnownSizes) {
  // Kinks are harder: a gradual change of slope does not stop a growing region as an offset does.
  expect_known_breaks({{0.3, 1.7, 1.65, 0.25, 4}, {1.0, 1.65, 1.7, 0.3, 4}, {1.9, 1.75, 1.6, 0.2, 4},
                       {0.7, 2.3, 1.65, 1.0, 3}, {1.5, 2.2, 1.7, 1.0, 3}},
                      DetectOptions{});
}

// Without the Table E preference the same search finds breaks far from 0.25–2 mm.
TEST(RegionDetect, SyntheticBreaksOutsideTableEWithoutThePreference) {
  DetectOptions o;
  o.table_e_mm.reset();
  expect_known_breaks({{0.12, 1.7, 1.7, 0.25, 4}, {5.0, 1.62, 1.72, 0.2, 4}, {9.0, 1.7, 1.65, 0.25, 4}}, o);
}

// Held-out synthetic sets of realistic shape (synthetic_sieve.h): how the detector does on data
// it never saw. Reported by kind of break and by where the break lies.
TEST(RegionDetect, SyntheticHeldOutSets) {
  const int n = 200;
  std::map<std::string, std::pair<int, int>> by;  // key → (hits, regions)
  int total = 0, oracle = 0, no_table_e = 0;
  DetectOptions no_prior;
  no_prior.table_e_mm.reset();
  for (int i = 0; i < n; ++i) {
    const SyntheticSieve t = make_random_sieve(1000 + i);
    const NsData d = ns_of(t);
    const RegionAnalysis ra = auto_regions(d, DetectOptions{});
    const auto& sp = t.spec;
    const RegionAnalysis rn = auto_regions(d, no_prior);
    no_table_e += (rn.fine.ok && std::abs(rn.fine.line.slope + sp.fine_exponent) < 0.05) +
                  (rn.intermediate.ok &&
                   std::abs(rn.intermediate.line.slope + sp.inter_exponent) < 0.05);
    const int h = (ra.fine.ok && std::abs(ra.fine.line.slope + sp.fine_exponent) < 0.05) +
                  (ra.intermediate.ok &&
                   std::abs(ra.intermediate.line.slope + sp.inter_exponent) < 0.05);
    total += h;
    const bool inside = sp.break_mm >= 0.25 && sp.break_mm <= 2;
    for (const std::string& key : {std::string(sp.offset < 1 ? "offset" : "kink"),
                                  std::string(inside ? "break 0.25–2 mm" : "break outside 0.25–2 mm"),
                                  t.family}) {
      by[key].first += h;
      by[key].second += 2;
    }
    // The same regressions on the true windows, for scale: what the noise alone allows.
    const Region f = fit_region(d, points_in_window(d, 0, sp.break_mm));
    const Region in = fit_region(d, points_in_window(d, sp.break_mm, sp.cutoff_mm / 2));
    oracle += (f.ok && std::abs(f.line.slope + sp.fine_exponent) < 0.05) +
              (in.ok && std::abs(in.line.slope + sp.inter_exponent) < 0.05);
  }
  for (const auto& [k, v] : by)
    std::printf("%-28s %3d of %3d regions within 0.05 (%.0f %%)\n", k.c_str(), v.first, v.second,
                100.0 * v.first / v.second);
  std::printf("all: %d of %d (%.1f %%); without the Table E preference: %d (%.1f %%); true "
              "windows: %d (%.1f %%)\n",
              total, 2 * n, 100.0 * total / (2 * n), no_table_e, 100.0 * no_table_e / (2 * n),
              oracle, 100.0 * oracle / (2 * n));
  EXPECT_GE(total, 0.7 * 2 * n);
}

// The report: every candidate has a verdict and a reason; exactly one is chosen, and its windows
// are the regions'.
TEST(RegionDetect, CandidatesCarryVerdictsAndReasons) {
  const auto j = fit_sieve_text(read_file(fixture_dir() + "/E1_6gm.csv"), [] {
    FitOptions o;
    o.law = "none";
    return o;
  }())["regions"];
  const auto& a = j["auto"];
  EXPECT_EQ(a["detector"], "thesis_criteria");
  EXPECT_EQ(a["criteria"]["alpha"], 0.05);
  int chosen = 0;
  for (const auto& c : a["candidates"]) {
    EXPECT_FALSE(c["reason"].get<std::string>().empty()) << c.dump();
    if (c["verdict"] == "chosen") {
      ++chosen;
      EXPECT_EQ(c["fine_window_mm"], j["fine"]["window_mm"]);
      EXPECT_EQ(c["intermediate_window_mm"], j["intermediate"]["window_mm"]);
    }
  }
  EXPECT_EQ(chosen, 1);
  EXPECT_EQ(a["break_mm"], 1.0);  // E1 6 g/m: the published 1 mm break
  EXPECT_NE(a["intermediate_end"].get<std::string>().find("prediction interval"), std::string::npos);
}

}  // namespace
}  // namespace brisance::analysis
