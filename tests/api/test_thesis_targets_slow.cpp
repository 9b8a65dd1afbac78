// The thesis's figures on the thesis's terms: the shipped examples, measured with the thesis's
// own estimators (estimators.* in the result), against the published values. One test per
// target; each fails with the measured value, the target and the passage it comes from, so a
// red test says by how much a target is missed (docs/validation.md keeps the table).
//   - Paper III Table 2: cylinder_blast at 35 / 85 / 166 MPa at Paper III's stated settings
//     (random 2+3 mm, P_post = 0.0025 P_peak) with the bending weight chosen at 85 MPa
//     (docs/calibration.md: 0.2), on its half-length cylinder to 200 µs; mpf_eq3 crushing,
//     branching_merging and boulders each within 12 percentage points.
//   - Paper IV Table IV: crack_cube with 5 packings, fines_regression.alpha within the paper's
//     ±1σ at p0 = 0 and +0.15, >= 2.1 at p0 = −0.2 and steeper there than at 0; the cube stays
//     whole (largest fragment above half the mass) up to p0 = +0.05.
//   - Paper II Fig. 4: inflation's fines exponent 5/3 ± 0.15 at 120 and at 150 µs; grinding's
//     crushing slope β in 2.4–3.4 with no whole-body spin.
//   - Paper III Table 1: the lattice's P-wave speed (the default material and beam width on a
//     random packing) within 10 % of the mortar's 3069 m/s.
// Minutes to tens of minutes each on two cores, hence "Slow".
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/api/run_job.h"
#include "engine/io/job_schema.h"
#include "engine/verify/packed_bar_wave.h"
#include "tests/api/small_jobs.h"

namespace brisance {
namespace {

using json = nlohmann::json;

using small_jobs::example;

double number_or_nan(const json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

struct Table2Row {
  double P_MPa, crushing, branching_merging, boulders;  // percent
};

void expect_table2(const Table2Row& row) {
  json job = example("cylinder_blast");
  job["load"]["P_peak_MPa"] = row.P_MPa;
  // Paper III's settings and the calibrated bending weight (docs/calibration.md, trial s5).
  job["scene"]["particle_diameter_mm"] = 2;
  job["scene"]["particle_diameter_2_mm"] = 3;
  job["scene"]["length_mm"] = 140;
  job["load"]["post_fraction"] = 0.0025;
  job["material"]["bending_factor"] = 0.2;
  job["run"]["t_end_us"] = 200;
  const json r = run_job(job, {});
  ASSERT_EQ(r["status"], "succeeded");
  const json& m = r["estimators"]["mpf_eq3"];
  ASSERT_EQ(m["status"], "ok") << m.dump();
  const double cr = 100 * number_or_nan(m, "crushing");
  const double bm = 100 * number_or_nan(m, "branching_merging");
  const double bo = 100 * number_or_nan(m, "boulders");
  std::printf("[Table 2, %g MPa] crushing %.1f %%, branching-merging %.1f %%, boulders %.1f %% "
              "(thesis %.1f / %.1f / %.1f), r_max %.1f mm, largest %.3f\n",
              row.P_MPa, cr, bm, bo, row.crushing, row.branching_merging, row.boulders,
              number_or_nan(m, "r_max_mm"), r["fragments"]["largest_mass_fraction"].get<double>());
  const char* passage = " (Paper III Table 2, target ±12 percentage points)";
  EXPECT_NEAR(cr, row.crushing, 12) << row.P_MPa << " MPa: crushing " << cr << " %, thesis "
                                    << row.crushing << " %" << passage;
  EXPECT_NEAR(bm, row.branching_merging, 12)
      << row.P_MPa << " MPa: branching-merging " << bm << " %, thesis " << row.branching_merging
      << " %" << passage;
  EXPECT_NEAR(bo, row.boulders, 12) << row.P_MPa << " MPa: boulders " << bo << " %, thesis "
                                    << row.boulders << " %" << passage;
}

TEST(ThesisTargetsSlow, CylinderTable2At35MPa) { expect_table2({35, 4.5, 1.5, 94.0}); }
TEST(ThesisTargetsSlow, CylinderTable2At85MPa) { expect_table2({85, 26.5, 19.6, 53.9}); }
TEST(ThesisTargetsSlow, CylinderTable2At166MPa) { expect_table2({166, 37.5, 55.3, 7.1}); }

struct CubeLevel {
  double alpha;
  double smallest_largest;  // over the packings: each one's largest fragment / its mass
};

// Each packing's largest fragment over its own mass, from the run's fragments.csv (columns
// replica, fragment, size_particles, mass_kg, ...): the result's largest_mass_fraction is over
// the five packings' summed mass, where a whole cube is only ~1/5.
std::vector<double> largest_per_replica(const std::filesystem::path& csv, int replicas) {
  std::vector<double> largest(replicas, 0), total(replicas, 0);
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string replica, fragment, size, mass;
    std::getline(row, replica, ',');
    std::getline(row, fragment, ',');
    std::getline(row, size, ',');
    std::getline(row, mass, ',');
    const int k = std::stoi(replica);
    const double m = std::stod(mass);
    if (k < 0 || k >= replicas) continue;
    largest[k] = std::max(largest[k], m);
    total[k] += m;
  }
  for (int k = 0; k < replicas; ++k) largest[k] = total[k] > 0 ? largest[k] / total[k] : NAN;
  return largest;
}

CubeLevel crack_cube_at(double p0) {
  json job = example("crack_cube");
  job["load"]["p0"] = p0;
  job["replicas"] = 5;
  std::string templ = (std::filesystem::temp_directory_path() / "brisance-cube-XXXXXX").string();
  const std::filesystem::path dir = ::mkdtemp(templ.data());
  RunControl control;
  control.output_dir = dir.string();
  control.snapshots = false;
  const json r = run_job(job, control);
  EXPECT_EQ(r["status"], "succeeded") << p0;
  const json& f = r["estimators"]["fines_regression"];
  const std::vector<double> largest = largest_per_replica(dir / "fragments.csv", 5);
  std::filesystem::remove_all(dir);
  const CubeLevel c{number_or_nan(f, "alpha"), *std::min_element(largest.begin(), largest.end())};
  std::printf("[Table IV] p0 %+.2f: fines alpha %.3f ± %.3f, s_f %.3g, weighted alpha %.3f, "
              "largest fragment per packing",
              p0, c.alpha, number_or_nan(f, "alpha_err"), number_or_nan(f, "s_f"),
              number_or_nan(f["weighted"], "alpha"));
  for (const double l : largest) std::printf(" %.3f", l);
  std::printf("\n");
  return c;
}

TEST(ThesisTargetsSlow, CrackCubeTableIV) {
  // Paper IV Table IV: α = 2.357 ± 0.082 / 1.694 ± 0.263 / 1.881 ± 0.250 / 1.524 ± 0.175 at
  // p0 = −0.2 / 0 / +0.05 / +0.15; the three highest levels split the cube. Four levels × five
  // packings of ~27k particles: 20 runs of ~2 min each on one core of the shared machine.
  const CubeLevel m20 = crack_cube_at(-0.2), zero = crack_cube_at(0.0),
                  p05 = crack_cube_at(0.05), p15 = crack_cube_at(0.15);
  EXPECT_NEAR(zero.alpha, 1.694, 0.263) << "p0 = 0: fines alpha " << zero.alpha
                                        << ", Paper IV 1.694 ± 0.263";
  EXPECT_NEAR(p15.alpha, 1.524, 0.175) << "p0 = +0.15: fines alpha " << p15.alpha
                                       << ", Paper IV 1.524 ± 0.175";
  EXPECT_GE(m20.alpha, 2.1) << "p0 = −0.2: fines alpha " << m20.alpha << ", target >= 2.1";
  EXPECT_GT(m20.alpha, zero.alpha) << "fines alpha at p0 = −0.2 (" << m20.alpha
                                   << ") not steeper than at 0 (" << zero.alpha << ")";
  for (const auto& [p0, c] : {std::pair{-0.2, m20}, std::pair{0.0, zero}, std::pair{0.05, p05}})
    EXPECT_GT(c.smallest_largest, 0.5)
        << "p0 = " << p0 << ": a packing's largest fragment holds " << c.smallest_largest
        << " of its cube; every cube should stay whole (Paper IV: split only at +0.07 and above)";
}

double inflation_alpha_at(double t_end_us) {
  json job = example("inflation");
  job["run"]["t_end_us"] = t_end_us;
  const json r = run_job(job, {});
  EXPECT_EQ(r["status"], "succeeded");
  const json& f = r["estimators"]["fines_regression"];
  const double a = number_or_nan(f, "alpha");
  std::printf("[inflation %g us] fines alpha %.3f ± %.3f, weighted %.3f, largest %.3f\n", t_end_us,
              a, number_or_nan(f, "alpha_err"), number_or_nan(f["weighted"], "alpha"),
              r["fragments"]["largest_mass_fraction"].get<double>());
  return a;
}

TEST(ThesisTargetsSlow, InflationFinesExponentAt120And150us) {
  for (const double t : {120.0, 150.0}) {
    const double a = inflation_alpha_at(t);
    EXPECT_NEAR(a, 5.0 / 3.0, 0.15) << "inflation stopped at " << t << " us: fines alpha " << a
                                    << ", target 5/3 ± 0.15 (Paper II Fig. 4a)";
  }
}

TEST(ThesisTargetsSlow, GrindingCrushingSlopeWithoutSpin) {
  const json r = run_job(example("grinding"), {});
  ASSERT_EQ(r["status"], "succeeded");
  const json& c = r["estimators"]["crushing_slope"];
  const double beta = number_or_nan(c, "beta");
  const double spin = number_or_nan(r["grinding"], "spin_ratio");
  std::printf("[grinding] crushing slope beta %.3f ± %.3f, spin ratio %.3f, rim speed %.3g m/s\n",
              beta, number_or_nan(c, "beta_err"), spin,
              number_or_nan(r["grinding"], "rim_speed_m_s"));
  EXPECT_GE(beta, 2.4) << "grinding: crushing slope " << beta << ", target 2.4–3.4 (Paper II 2.9)";
  EXPECT_LE(beta, 3.4) << "grinding: crushing slope " << beta << ", target 2.4–3.4 (Paper II 2.9)";
  EXPECT_LT(spin, 0.1) << "grinding: the whole body turns (spin ratio " << spin << ")";
}

TEST(ThesisTargetsSlow, LatticePWaveSpeedWithin10PercentOfMortar) {
  // The calibration's own bar (bench/drivers/scene_wave_speed: 3 × 3 × 9 mm of 0.1 mm random
  // particles, ~83k, about a minute on two cores) with the shipped crack cube's material and
  // beam width (the default chosen on the crack cube, docs/calibration.md).
  const json cube = validate_job(example("crack_cube"));
  const double w = cube["scene"]["beam_width_factor"].get<double>();
  const verify::PackedBarWave bar = verify::measure_packed_bar_wave("random", w, 3, 9, 0.1, cube["material"]);
  const double mortar_m_s = 3069;  // Paper III Table 1 (± 62 m/s)
  std::printf("[P-wave] measured %.0f m/s (affine %.0f), beam width %.2f d, %zu particles; "
              "mortar %.0f m/s (%+.1f %%)\n",
              bar.c_measured_m_s, bar.c_affine_m_s, w, bar.particles, mortar_m_s,
              100 * (bar.c_measured_m_s / mortar_m_s - 1));
  EXPECT_NEAR(bar.c_measured_m_s, mortar_m_s, 0.1 * mortar_m_s)
      << "lattice P-wave speed " << bar.c_measured_m_s << " m/s, the mortar's " << mortar_m_s
      << " m/s ± 10 % (Paper III Table 1)";
}

}  // namespace
}  // namespace brisance
