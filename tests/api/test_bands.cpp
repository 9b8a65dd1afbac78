// Layered-cylinder analysis (seed Paper III Fig. 15): band masses on hand-made fragments with
// masses known exactly, the refusals of bad band radii, and the `bands` object of a real run.
#include <gtest/gtest.h>

#include <fstream>

#include "engine/api/bands.h"
#include "engine/api/run_job.h"
#include "engine/common/error.h"
#include "engine/io/job_schema.h"

namespace brisance {
namespace {

using json = nlohmann::json;

/// Particles at known initial distances (mm) with known masses and fragments:
///   A = {0}            s = 1   at 10 mm, 1 kg
///   B = {1, 2, 3}      s = 3   at 20 / 40 / 60 mm, 2 / 3 / 4 kg (spans all three bands)
///   C = {4}            s = 1   exactly on the 30 mm edge, 5 kg (belongs to the outer band)
///   E = 10 particles   s = 10  at 60 mm, 0.5 kg each (small: s <= 10)
///   F = 11 particles   s = 11  at 69 mm, 0.25 kg each (not small)
///   G = {last}         s = 1   at 75 mm, beyond the 70 mm radius: counted in the last band
struct HandMade {
  std::vector<double> distance_m, mass_kg;
  std::vector<std::uint32_t> fragment_of;
  std::vector<std::uint64_t> size;
  void add(double r_mm, double m, std::uint32_t f) {
    distance_m.push_back(r_mm * 1e-3);
    mass_kg.push_back(m);
    fragment_of.push_back(f);
  }
};

HandMade hand_made() {
  HandMade h;
  h.size = {1, 3, 1, 10, 11, 1};
  h.add(10, 1.0, 0);
  h.add(20, 2.0, 1);
  h.add(40, 3.0, 1);
  h.add(60, 4.0, 1);
  h.add(30, 5.0, 2);
  for (int k = 0; k < 10; ++k) h.add(60, 0.5, 3);
  for (int k = 0; k < 11; ++k) h.add(69, 0.25, 4);
  h.add(75, 1.0, 5);
  return h;
}

TEST(Bands, HandMadeFragmentsGiveExactBandMasses) {
  const HandMade h = hand_made();
  BandAccumulator b(5, {30, 50}, 70);
  b.add(h.distance_m, h.mass_kg, h.fragment_of, h.size);
  ASSERT_EQ(b.bands(), 3u);
  // band 0 (5–30): A 1 kg single, B's 2 kg small
  EXPECT_DOUBLE_EQ(b.mass_kg(0), 3.0);
  EXPECT_DOUBLE_EQ(b.single_particle_mass_kg(0), 1.0);
  EXPECT_DOUBLE_EQ(b.small_fragment_mass_kg(0), 3.0);
  // band 1 (30–50): C 5 kg single (on the edge), B's 3 kg small
  EXPECT_DOUBLE_EQ(b.mass_kg(1), 8.0);
  EXPECT_DOUBLE_EQ(b.single_particle_mass_kg(1), 5.0);
  EXPECT_DOUBLE_EQ(b.small_fragment_mass_kg(1), 8.0);
  // band 2 (50–70): B's 4, E's 5, F's 2.75, G's 1 kg
  EXPECT_DOUBLE_EQ(b.mass_kg(2), 12.75);
  EXPECT_DOUBLE_EQ(b.single_particle_mass_kg(2), 1.0);
  EXPECT_DOUBLE_EQ(b.small_fragment_mass_kg(2), 10.0);

  const json j = b.to_json();
  EXPECT_EQ(j["edges_mm"], json::parse("[30.0, 50.0]"));
  EXPECT_EQ(j["small_fragment_max_particles"], 10);
  EXPECT_DOUBLE_EQ(j["single_particle_mass_kg"].get<double>(), 7.0);
  EXPECT_DOUBLE_EQ(j["outer_to_inner_single_particle_mass"].get<double>(), 1.0);
  const json& l = j["layers"];
  ASSERT_EQ(l.size(), 3u);
  EXPECT_DOUBLE_EQ(l[0]["r_inner_mm"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(l[2]["r_outer_mm"].get<double>(), 70.0);
  EXPECT_EQ(l[2]["particles"], 1 + 10 + 11 + 1);
  EXPECT_DOUBLE_EQ(l[1]["single_particle_fraction"].get<double>(), 5.0 / 8.0);
  EXPECT_DOUBLE_EQ(l[2]["small_fragment_fraction"].get<double>(), 10.0 / 12.75);
  EXPECT_DOUBLE_EQ(l[1]["single_particle_share"].get<double>(), 5.0 / 7.0);
}

TEST(Bands, ReplicasAccumulateAndEmptyBandsGiveNullFractions) {
  const HandMade h = hand_made();
  BandAccumulator b(5, {30, 50, 68}, 70);
  b.add(h.distance_m, h.mass_kg, h.fragment_of, h.size);
  b.add(h.distance_m, h.mass_kg, h.fragment_of, h.size);
  EXPECT_DOUBLE_EQ(b.mass_kg(1), 16.0);
  EXPECT_DOUBLE_EQ(b.single_particle_mass_kg(1), 10.0);
  // 50–68 mm holds B's 4 kg and E: 2 × 9 kg; 68–70 mm holds F and G
  EXPECT_DOUBLE_EQ(b.mass_kg(2), 18.0);
  EXPECT_DOUBLE_EQ(b.mass_kg(3), 7.5);
  BandAccumulator none(5, {30}, 70);
  none.add({0.01}, {1.0}, {0}, {2});
  const json j = none.to_json();
  EXPECT_TRUE(j["layers"][1]["single_particle_fraction"].is_null());
  EXPECT_TRUE(j["layers"][0]["single_particle_share"].is_null());
  EXPECT_TRUE(j["outer_to_inner_single_particle_mass"].is_null());
}

TEST(Bands, RefusesRadiiOutsideTheCylinderOrOutOfOrder) {
  auto pointer_of = [](auto make) {
    try {
      make();
    } catch (const InputError& e) {
      return e.pointer();
    }
    return std::string("no error");
  };
  EXPECT_EQ(pointer_of([] { BandAccumulator(5, {50, 30}, 70); }), "/analysis/bands_mm/1");
  EXPECT_EQ(pointer_of([] { BandAccumulator(5, {80}, 70); }), "/analysis/bands_mm/0");
  EXPECT_EQ(pointer_of([] { BandAccumulator(5, {4}, 70); }), "/analysis/bands_mm/0");
  BandAccumulator b(5, {30}, 70);
  EXPECT_THROW(b.add({0.01, 0.02}, {1.0}, {0, 0}, {2}), InputError);
  EXPECT_THROW(b.add({0.01}, {1.0}, {3}, {2}), InputError);
}

json small_cylinder() {
  std::ifstream in(std::string(BRISANCE_SOURCE_DIR) + "/examples/cylinder_blast.json");
  json job = json::parse(in);
  job["scene"]["diameter_mm"] = 30;
  job["scene"]["length_mm"] = 20;
  job["scene"]["hole_diameter_mm"] = 6;
  job["scene"]["particle_diameter_mm"] = 2;
  job["scene"]["packing"] = "fcc";
  job["load"]["stemming_mm"] = 5;
  job["load"]["P_peak_MPa"] = 20;
  job["run"]["t_end_us"] = 4;
  job["analysis"] = {{"fit", "none"}, {"bands_mm", {7, 11}}};
  return job;
}

TEST(Bands, CylinderRunReportsBandsThatSumToTheSpecimen) {
  const json result = run_job(small_cylinder(), {});
  ASSERT_TRUE(result.contains("bands"));
  EXPECT_EQ(validate_result(result), std::vector<std::string>{});
  const json& l = result["bands"]["layers"];
  ASSERT_EQ(l.size(), 3u);
  EXPECT_DOUBLE_EQ(l[0]["r_inner_mm"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(l[1]["r_inner_mm"].get<double>(), 7.0);
  EXPECT_DOUBLE_EQ(l[2]["r_outer_mm"].get<double>(), 15.0);
  std::uint64_t n = 0;
  for (const auto& b : l) {
    n += b["particles"].get<std::uint64_t>();
    EXPECT_GT(b["particles"].get<std::uint64_t>(), 0u);
    EXPECT_LE(b["single_particle_mass_kg"].get<double>(), b["small_fragment_mass_kg"].get<double>());
    EXPECT_LE(b["small_fragment_mass_kg"].get<double>(), b["mass_kg"].get<double>());
  }
  EXPECT_EQ(n, result["fragments"]["particles"].get<std::uint64_t>());
}

TEST(Bands, OnlyCylindersAndOnlyRadiiInsideThem) {
  json job = small_cylinder();
  job["analysis"]["bands_mm"] = {7, 20};
  try {
    run_job(job, {});
    FAIL() << "a band radius beyond the 15 mm cylinder radius was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/analysis/bands_mm/1");
    EXPECT_NE(std::string(e.what()).find("15"), std::string::npos) << e.what();
  }
  // Absent, the default radii 30 and 50 mm are kept only where they fit: none in R = 15 mm.
  json defaulted = small_cylinder();
  defaulted["analysis"].erase("bands_mm");
  const json one = run_job(defaulted, {});
  ASSERT_EQ(one["bands"]["layers"].size(), 1u);
  EXPECT_EQ(one["bands"]["edges_mm"], json::array());
  EXPECT_DOUBLE_EQ(one["bands"]["layers"][0]["r_outer_mm"].get<double>(), 15.0);
  json box = {{"scene", {{"kind", "box"}, {"size_mm", {4, 4, 4}}, {"particle_diameter_mm", 1}}},
              {"run", {{"t_end_us", 0.5}}},
              {"analysis", {{"fit", "none"}}}};
  EXPECT_FALSE(run_job(box, {}).contains("bands"));
}

}  // namespace
}  // namespace brisance
