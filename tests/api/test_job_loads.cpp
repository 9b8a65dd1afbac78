// Loads wired into jobs: a small blasted cylinder through run_job, the loads' placement through
// add_job_loads, and the refusals of loads that do not fit the scene.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "engine/api/load_factory.h"
#include "engine/api/run_job.h"
#include "engine/io/job_schema.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/scene/scene_builder.h"
#include "tests/api/small_jobs.h"

namespace brisance {
namespace {

using json = nlohmann::json;

using small_jobs::small_blast;

double radius_m(const ParticleStore& p, std::uint32_t i) { return std::hypot(p.px[i], p.py[i]); }

TEST(JobLoads, ExampleIsTheLabCylinder) {
  std::ifstream in(std::string(BRISANCE_SOURCE_DIR) + "/examples/cylinder_blast.json");
  const json job = validate_job(json::parse(in));
  EXPECT_EQ(job["scene"]["kind"], "cylinder");
  EXPECT_EQ(job["scene"]["diameter_mm"], 140);
  EXPECT_EQ(job["scene"]["length_mm"], 280);
  EXPECT_EQ(job["scene"]["hole_diameter_mm"], 10);
  EXPECT_TRUE(job["scene"]["quiet_mantle"].get<bool>());
  EXPECT_EQ(job["load"]["kind"], "borehole");
  EXPECT_EQ(job["load"]["stemming_mm"], 20);
  EXPECT_EQ(job["load"]["vod_m_s"], 7300);
  EXPECT_EQ(job["load"]["P_peak_MPa"], 85);
}

TEST(JobLoads, SmallBlastBreaksBeamsAndMakesFragments) {
  const json result = run_job(small_blast(), {});
  EXPECT_EQ(result["status"], "succeeded");
  EXPECT_GT(result["broken_beams"].get<std::uint64_t>(), 0u);
  EXPECT_GT(result["energy"]["external_work_J"].get<double>(), 0.0);
  EXPECT_GT(result["fragments"]["count"].get<std::uint64_t>(), 1u);
  std::printf("[small blast] %llu particles, %llu steps, %llu broken beams, %llu fragments, "
              "work %.3e J, %.3g particle-steps/s\n",
              static_cast<unsigned long long>(result["replicas"][0]["particles"].get<std::uint64_t>()),
              static_cast<unsigned long long>(result["timing"]["steps"].get<std::uint64_t>()),
              static_cast<unsigned long long>(result["broken_beams"].get<std::uint64_t>()),
              static_cast<unsigned long long>(result["fragments"]["count"].get<std::uint64_t>()),
              result["energy"]["external_work_J"].get<double>(),
              result["timing"]["particle_steps_per_s"].get<double>());
}

// Where the beams break: the pressure acts on the hole wall, so early damage must sit near it,
// not at the mantle (which would mean the load or the quiet boundary is placed wrongly).
TEST(JobLoads, BlastDamageStartsAtTheBorehole) {
  json job = small_blast();
  job["run"]["t_end_us"] = 4;
  job = validate_job(job);
  const json& scene = job["scene"];
  const Material mat = material_from_job(job["material"]);
  SceneSummary summary;
  Model model = build_scene(scene, mat, 1, &summary);
  Adjacency adj;
  adj.build(model.particles.size(), model.beams);
  const ContactParameters cp = ContactParameters::from(model.material, summary.d_min_m);
  const double dt = 0.5 * stable_timestep(model, adj, cp.stiffness_N_m, cp.damping_ratio).dt_crit_s;
  Simulation sim(model, {.dt_s = dt});
  add_job_loads(job, model, sim);
  sim.start();
  while (sim.time_s() < 4e-6) sim.step();
  ASSERT_GT(sim.broken_beams(), 0u);
  const double R_hole = 3e-3, R_out = 15e-3;
  std::size_t near = 0, far = 0;
  for (std::size_t b = 0; b < model.beams.size(); ++b) {
    if (model.beams.intact[b]) continue;
    const double r = 0.5 * (radius_m(model.particles, model.beams.i[b]) +
                            radius_m(model.particles, model.beams.j[b]));
    (r < 0.5 * (R_hole + R_out) ? near : far) += 1;
  }
  EXPECT_GT(near, far) << "broken beams: " << near << " in the inner half, " << far << " outside";
}

TEST(JobLoads, BoreholeOnABoxIsRefused) {
  json job = {{"scene", {{"kind", "box"}}}, {"load", {{"kind", "borehole"}}}};
  try {
    validate_job(job);
    FAIL() << "a borehole load on a box was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/load/kind");
    EXPECT_NE(std::string(e.what()).find("hole_diameter_mm"), std::string::npos) << e.what();
  }
}

TEST(JobLoads, BoreholeWithoutAHoleIsRefused) {
  json job = {{"scene", {{"kind", "cylinder"}, {"hole_diameter_mm", 0}}},
              {"load", {{"kind", "borehole"}}}};
  try {
    validate_job(job);
    FAIL() << "a borehole load on a cylinder without a hole was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/load/kind");
  }
}

TEST(JobLoads, StemmingLongerThanTheCylinderNamesTheJobField) {
  json job = small_blast();
  job["load"]["stemming_mm"] = 40;
  job["run"]["t_end_us"] = 0.1;
  try {
    run_job(job, {});
    FAIL() << "stemming longer than the cylinder was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/load/stemming_mm") << e.what();
  }
}

TEST(JobLoads, InflationAndGrindingRunAndDoWork) {
  for (const char* kind : {"inflation", "grinding"}) {
    json job = small_blast();
    job["scene"]["hole_diameter_mm"] = 0;
    job["scene"]["quiet_mantle"] = false;
    job["load"] = {{"kind", kind}};
    job["run"]["t_end_us"] = 2;
    const json result = run_job(job, {});
    EXPECT_EQ(result["status"], "succeeded") << kind;
    EXPECT_GT(result["energy"]["external_work_J"].get<double>(), 0.0) << kind;
  }
}

// The shipped inflation and grinding examples shrunk to seconds (Ø24×12 mm, 2 mm particles,
// 30 µs): both loads must break the specimen into fragments, not merely do work on it.
TEST(JobLoads, TinyInflationAndGrindingJobsFracture) {
  for (const char* kind : {"inflation", "grinding"}) {
    const json job = small_jobs::tiny_body_force(kind);
    const json result = run_job(job, {});
    EXPECT_EQ(result["status"], "succeeded") << kind;
    EXPECT_GT(result["broken_beams"].get<std::uint64_t>(), 0u) << kind;
    EXPECT_GT(result["fragments"]["count"].get<std::uint64_t>(), 10u) << kind;
    EXPECT_LT(result["fragments"]["largest_mass_fraction"].get<double>(), 0.9) << kind;
    std::printf("[tiny %s] %llu particles, %llu fragments, largest %.3f\n", kind,
                static_cast<unsigned long long>(result["fragments"]["particles"].get<std::uint64_t>()),
                static_cast<unsigned long long>(result["fragments"]["count"].get<std::uint64_t>()),
                result["fragments"]["largest_mass_fraction"].get<double>());
  }
}

TEST(JobLoads, InflationOnABoxIsRefused) {
  json job = {{"scene", {{"kind", "box"}}}, {"load", {{"kind", "inflation"}}}};
  try {
    validate_job(job);
    FAIL() << "inflation on a box was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/load/kind");
  }
}

}  // namespace
}  // namespace brisance
