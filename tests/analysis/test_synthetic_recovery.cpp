// Synthetic recovery (issue 4 acceptance): fragment lists sampled from Eq. 3.2 (α = 5/3,
// s_f = 10, s_i = 10³, s_b = 10⁵) and from Eq. 3.1 (β = 2.5) — each parameter recovered within
// two standard errors in ≥ 90 % of 20 seeds; and automatic law selection picks the law the
// sample came from (crushing fines: "pre-stressed-like"; branching-merging fines:
// "momentum-trap-like").
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "engine/analysis/fit_api.h"
#include "tests/analysis/synthetic.h"

namespace brisance::analysis {
namespace {

using testing::TrueLaw;

nlohmann::json analyze_sample(const TrueLaw& law, std::uint64_t seed, const std::string& fit_law) {
  const auto sizes = testing::sample_fragments(law, seed);
  const double v_particle_m3 = 1e-12;  // 0.1 mm grains
  std::vector<double> vol(sizes.size());
  for (std::size_t i = 0; i < sizes.size(); ++i) vol[i] = sizes[i] * v_particle_m3;
  FitOptions o;
  o.law = fit_law;
  return analyze_fragments(sizes, vol, o);
}

struct Tally {
  int within = 0, total = 0;
  std::string detail;
};

void check(const nlohmann::json& fit, const char* name, double truth, Tally& t) {
  ++t.total;
  if (fit[name].is_null() || fit[std::string(name) + "_err"].is_null()) {
    t.detail += std::string(" ") + name + "=null";
    return;
  }
  const double v = fit[name], e = fit[std::string(name) + "_err"];
  if (std::abs(v - truth) <= 2 * e) {
    ++t.within;
  } else {
    t.detail += " " + std::string(name) + "=" + std::to_string(v) + "±" + std::to_string(e);
  }
}

void recovery(bool crushing, int seeds = 20) {
  TrueLaw law;
  law.crushing = crushing;
  const std::vector<const char*> names =
      crushing ? std::vector<const char*>{"alpha", "beta", "s_i", "s_b"}
               : std::vector<const char*>{"alpha", "s_f", "s_i", "s_b"};
  std::vector<Tally> tallies(names.size());
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto j = analyze_sample(law, seed, crushing ? "eq3_1" : "eq3_2");
    const auto& fit = j["fit"];
    ASSERT_EQ(fit["status"], "ok") << fit.dump();
    EXPECT_TRUE(fit["converged"].get<bool>()) << "seed " << seed;
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::string n = names[k];
      const double truth = n == "alpha" ? law.alpha
                           : n == "beta" ? law.beta
                           : n == "s_f"  ? law.s_f
                           : n == "s_i"  ? law.s_i
                                         : law.s_b;
      check(fit, names[k], truth, tallies[k]);
    }
  }
  for (std::size_t k = 0; k < names.size(); ++k)
    std::cout << (crushing ? "Eq. 3.1 " : "Eq. 3.2 ") << names[k] << ": within 2σ in "
              << tallies[k].within << "/" << tallies[k].total << "\n";
  for (std::size_t k = 0; k < names.size(); ++k)
    EXPECT_GE(tallies[k].within, (9 * seeds + 9) / 10) << names[k] << " within 2σ in " << tallies[k].within << "/"
                                     << tallies[k].total << ":" << tallies[k].detail;
}

TEST(SyntheticRecovery, Eq32ParametersWithinTwoSigma) { recovery(false); }
TEST(SyntheticRecovery, Eq31ParametersWithinTwoSigma) { recovery(true); }
// The same criterion on more seeds (ctest label slow).
TEST(SyntheticRecoverySlow, HundredSeedsEachLaw) {
  recovery(false, 100);
  recovery(true, 100);
}

// The decisive physical check: crushing fines (Eq. 3.1 sample) must select eq3_1,
// branching-merging fines (Eq. 3.2 sample) eq3_2, with all three terms kept.
TEST(SyntheticRecovery, AutoSelectsTheLawTheSampleCameFrom) {
  for (bool crushing : {false, true}) {
    TrueLaw law;
    law.crushing = crushing;
    int right = 0;
    std::string wrong;
    for (int seed = 101; seed <= 110; ++seed) {
      const auto fit = analyze_sample(law, seed, "auto")["fit"];
      const std::string want = crushing ? "eq3_1" : "eq3_2";
      if (fit["selected"] == want && fit["terms"].size() == 3)
        ++right;
      else
        wrong += " seed " + std::to_string(seed) + ": " + fit.value("variant", "?");
    }
    EXPECT_GE(right, 9) << (crushing ? "Eq. 3.1" : "Eq. 3.2") << " samples:" << wrong;
  }
}

}  // namespace
}  // namespace brisance::analysis
