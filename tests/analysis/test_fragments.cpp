// Fragments from beams (union–find), n(s) histogram, MPF and analyze_fragments' JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numeric>
#include <random>

#include "engine/analysis/fit_api.h"
#include "engine/analysis/size_distribution.h"
#include "engine/common/error.h"
#include "tests/analysis/json_walk.h"
#include "tests/analysis/synthetic.h"

namespace brisance::analysis {
namespace {

TEST(LabelFragments, ChainsBrokenBeamsAndLoners) {
  // 0-1-2 joined, 3-4 joined, 2-3 broken, 5 alone.
  const std::uint32_t i[] = {0, 1, 2, 3};
  const std::uint32_t j[] = {1, 2, 3, 4};
  const std::uint8_t intact[] = {1, 1, 0, 1};
  const auto L = label_fragments(6, i, j, intact, 4);
  ASSERT_EQ(L.size.size(), 3u);
  EXPECT_EQ(L.size[0], 3u);
  EXPECT_EQ(L.size[1], 2u);
  EXPECT_EQ(L.size[2], 1u);
  EXPECT_EQ(L.fragment_of[0], L.fragment_of[2]);
  EXPECT_NE(L.fragment_of[2], L.fragment_of[3]);
  EXPECT_EQ(L.fragment_of[5], 2u);
  // Null intact: every beam holds.
  EXPECT_EQ(label_fragments(6, i, j, nullptr, 4).size.size(), 2u);
  const std::uint32_t bad[] = {7};
  EXPECT_THROW(label_fragments(6, i, bad, nullptr, 1), InputError);
}

TEST(LabelFragments, MatchesNaiveFloodFillOnRandomGraph) {
  std::mt19937 rng(3);
  const std::uint32_t n = 2000;
  std::vector<std::uint32_t> a, b;
  std::vector<std::uint8_t> ok;
  for (int k = 0; k < 2500; ++k) {
    a.push_back(rng() % n);
    b.push_back(rng() % n);
    ok.push_back(rng() % 3 != 0);
  }
  const auto L = label_fragments(n, a.data(), b.data(), ok.data(), a.size());
  // Flood fill reference.
  std::vector<std::vector<std::uint32_t>> adj(n);
  for (std::size_t k = 0; k < a.size(); ++k)
    if (ok[k]) {
      adj[a[k]].push_back(b[k]);
      adj[b[k]].push_back(a[k]);
    }
  std::vector<int> comp(n, -1);
  int nc = 0;
  for (std::uint32_t s = 0; s < n; ++s) {
    if (comp[s] >= 0) continue;
    std::vector<std::uint32_t> st{s};
    comp[s] = nc;
    while (!st.empty()) {
      auto u = st.back();
      st.pop_back();
      for (auto v : adj[u])
        if (comp[v] < 0) {
          comp[v] = nc;
          st.push_back(v);
        }
    }
    ++nc;
  }
  ASSERT_EQ(L.size.size(), static_cast<std::size_t>(nc));
  for (std::uint32_t p = 0; p < n; ++p) EXPECT_EQ(L.fragment_of[p], static_cast<std::uint32_t>(comp[p]));
  EXPECT_EQ(std::accumulate(L.size.begin(), L.size.end(), std::uint64_t{0}), n);
}

TEST(Histogram, CountsAreConservedAndExactBinsExact) {
  const auto sizes = testing::sample_fragments(testing::TrueLaw{}, 7, 0.05);
  const NsData d = fragments_to_ns(sizes, 0.1);
  std::uint64_t total = 0;
  std::map<std::uint64_t, std::uint64_t> exact;
  for (auto s : sizes)
    if (s <= 10) ++exact[s];
  for (const auto& p : d.points) {
    total += p.count;
    EXPECT_GT(p.n, 0);
    EXPECT_LT(p.s_lo, p.s);
    EXPECT_GT(p.s_hi, p.s);
    if (!p.bin_average) {
      EXPECT_EQ(p.count, exact[static_cast<std::uint64_t>(p.s)]);
    } else {
      EXPECT_GE(p.count, 10u);  // sparse bins merged
      EXPECT_NEAR(p.n, p.count / (p.s_hi - p.s_lo), 1e-9 * p.n);
    }
  }
  EXPECT_EQ(total, sizes.size());
  for (std::size_t k = 1; k < d.points.size(); ++k)
    EXPECT_NEAR(d.points[k].s_lo, d.points[k - 1].s_hi, 1e-9);
}

TEST(Mpf, MonotoneEndsAtOne) {
  std::vector<double> x{0.1, 0.2, 0.2, 1.0, 10.0}, m{1, 1, 2, 4, 8};
  const auto c = mpf_curve(x, m, 10);
  ASSERT_FALSE(c.empty());
  EXPECT_DOUBLE_EQ(c.back().second, 1.0);
  for (std::size_t k = 1; k < c.size(); ++k) {
    EXPECT_GE(c[k].second, c[k - 1].second);
    EXPECT_GT(c[k].first, c[k - 1].first);
  }
  // Fraction passing 1 mm: masses of x ≤ 1 = 8/16.
  int checked = 0;
  for (const auto& [xx, f] : c) {
    if (std::abs(xx - 1.0) < 1e-9) {
      EXPECT_NEAR(f, 0.5, 1e-12);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 1);
}

TEST(AnalyzeFragments, ResultFieldsOfDesign7) {
  const auto sizes = testing::sample_fragments(testing::TrueLaw{}, 11, 0.2);
  std::vector<double> vol;
  for (auto s : sizes) vol.push_back(s * 5.2e-13);
  const auto j = analyze_fragments(sizes, vol, FitOptions{});
  const auto& fr = j["fragments"];
  EXPECT_EQ(fr["count"].get<std::size_t>(), sizes.size());
  const double largest = *std::max_element(sizes.begin(), sizes.end());
  const double total = std::accumulate(sizes.begin(), sizes.end(), 0.0);
  EXPECT_NEAR(fr["largest_mass_fraction"].get<double>(), largest / total, 1e-9);
  EXPECT_GT(fr["n_s"].size(), 10u);
  EXPECT_GT(fr["mpf"].size(), 5u);
  const auto& f = j["fit"];
  for (const char* k : {"selected", "alpha", "alpha_err", "beta", "beta_err", "s_f", "s_f_err", "s_i",
                        "s_i_err", "s_b", "s_b_err", "r2", "aicc", "converged", "warnings"})
    EXPECT_TRUE(f.contains(k)) << k;
  for (const char* r : {"fine", "intermediate"})
    for (const char* k : {"slope", "slope_err", "lnC", "n_points", "r2", "window_mm"})
      EXPECT_TRUE(j["regions"][r].contains(k)) << r << "." << k;
  for (const char* k : {"F_resvar", "p_resvar", "F_grad", "p_grad", "F_int", "p_int"})
    EXPECT_TRUE(j["regions"]["comparison"].contains(k)) << k;
  EXPECT_EQ(testing::first_non_finite(j), "");
}

TEST(AnalyzeFragments, BadInputAndEmpty) {
  EXPECT_THROW(analyze_fragments({1, 2}, {1e-12}, FitOptions{}), InputError);
  EXPECT_THROW(analyze_fragments({0}, {1e-12}, FitOptions{}), InputError);
  EXPECT_THROW(analyze_fragments({1}, {-1.0}, FitOptions{}), InputError);
  EXPECT_THROW(analyze_fragments({1}, {NAN}, FitOptions{}), InputError);
  const auto j = analyze_fragments({}, {}, FitOptions{});
  EXPECT_EQ(j["fit"]["status"], "failed");
  EXPECT_EQ(j["fragments"]["count"], 0);
  // One intact block: nothing to fit, but a clean answer.
  const auto one = analyze_fragments({1000}, {1e-9}, FitOptions{});
  EXPECT_EQ(one["fit"]["status"], "failed");
  EXPECT_EQ(one["fragments"]["largest_mass_fraction"], 1.0);
  EXPECT_EQ(testing::first_non_finite(one), "");
}

}  // namespace
}  // namespace brisance::analysis
