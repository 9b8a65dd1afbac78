// The seed's validation figures at full size (DESIGN §6), run from the shipped examples:
//   - blasted lab cylinder at 35 / 85 / 166 MPa: largest-fragment mass fraction >= 0.8 / about
//     0.5 / <= 0.3 (Paper III Table 2: boulders 94 / 54 / 7 %);
//   - layered cylinder: more single-particle mass in the outer band than in the inner band
//     (Paper III Fig. 15, thesis Fig. 3.8a).
// Inflation and grinding (Paper II Fig. 4) are asserted with the thesis's own estimators in
// test_thesis_targets_slow.cpp.
// Minutes each on two cores, hence "Slow". A missed target fails with the measured value and the
// target in the message; the measured numbers are printed for the README's table.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "engine/api/run_job.h"

namespace brisance {
namespace {

using json = nlohmann::json;

json example(const char* name) {
  std::ifstream in(std::string(BRISANCE_SOURCE_DIR) + "/examples/" + name);
  return json::parse(in);
}

/// Mass fraction (particle-count fraction; equal for monodisperse packings) of the fragments with
/// at most `s_max` particles, summed from the exact-count part of n(s) (s <= 10; above, n(s) is
/// binned).
double mass_fraction_up_to(const json& result, double s_max) {
  double m = 0;
  for (const auto& p : result["fragments"]["n_s"]) {
    const double s = p[0].get<double>();
    if (s > s_max) break;
    m += s * p[1].get<double>();
  }
  return m / result["fragments"]["particles"].get<double>();
}

void print_summary(const char* what, const json& r) {
  const json& mf = r["fit"].contains("mass_fractions") ? r["fit"]["mass_fractions"] : json();
  std::printf("[%s] largest %.3f, fragments %llu, s=1 mass %.3f, s<=10 mass %.3f, fit %s "
              "alpha %s beta %s, mass fractions %s, wall %.0f s, %.3g particle-steps/s\n",
              what, r["fragments"]["largest_mass_fraction"].get<double>(),
              static_cast<unsigned long long>(r["fragments"]["count"].get<std::uint64_t>()),
              mass_fraction_up_to(r, 1), mass_fraction_up_to(r, 10),
              r["fit"].value("selected", std::string("-")).c_str(),
              r["fit"].contains("alpha") ? r["fit"]["alpha"].dump().c_str() : "-",
              r["fit"].contains("beta") ? r["fit"]["beta"].dump().c_str() : "-", mf.dump().c_str(),
              r["timing"]["wall_s"].get<double>(), r["timing"]["particle_steps_per_s"].get<double>());
}

TEST(CylinderValidationSlow, LargestFragmentFallsWithPeakPressure) {
  struct Case {
    double P_MPa, lo, hi;
    const char* target;
  };
  // Paper III Table 2: boulders 94 / 53.9 / 7.1 %; "about 0.5" read as 0.3–0.7.
  for (const Case c : {Case{35, 0.8, 1.0, ">= 0.8"}, Case{85, 0.3, 0.7, "about 0.5 (0.3-0.7)"},
                       Case{166, 0.0, 0.3, "<= 0.3"}}) {
    json job = example("cylinder_blast.json");
    job["load"]["P_peak_MPa"] = c.P_MPa;
    const json r = run_job(job, {});
    char what[64];
    std::snprintf(what, sizeof what, "cylinder %g MPa", c.P_MPa);
    print_summary(what, r);
    const double largest = r["fragments"]["largest_mass_fraction"].get<double>();
    EXPECT_TRUE(largest >= c.lo && largest <= c.hi)
        << "P_peak = " << c.P_MPa << " MPa: largest-fragment mass fraction " << largest
        << ", target " << c.target << " (Paper III Table 2 boulders 94 / 54 / 7 %)";
  }
}

TEST(CylinderValidationSlow, LayeredCylinderHasMoreFinesOutside) {
  const json r = run_job(example("layered_cylinder.json"), {});
  print_summary("layered cylinder", r);
  const json& l = r["bands"]["layers"];
  ASSERT_EQ(l.size(), 3u);
  for (const auto& b : l)
    std::printf("  band %g-%g mm: mass %.3f kg, single-particle %.4f kg, s<=10 %.4f kg\n",
                b["r_inner_mm"].get<double>(), b["r_outer_mm"].get<double>(),
                b["mass_kg"].get<double>(), b["single_particle_mass_kg"].get<double>(),
                b["small_fragment_mass_kg"].get<double>());
  const double inner = l[0]["single_particle_mass_kg"].get<double>();
  const double outer = l[2]["single_particle_mass_kg"].get<double>();
  const double middle = l[1]["single_particle_mass_kg"].get<double>();
  EXPECT_GT(outer, inner) << "single-particle mass: outer band " << outer << " kg, inner band "
                          << inner << " kg; target outer > inner (Paper III Fig. 15)";
  EXPECT_GT(outer + middle, inner)
      << "single-particle mass: outer two bands " << outer + middle << " kg, inner band " << inner
      << " kg; target: the core holds less than the other two together (thesis Fig. 3.8a)";
}

}  // namespace
}  // namespace brisance
