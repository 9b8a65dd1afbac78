// The crack cube as a job (Paper IV Fig. 4a): the crack_pressure load's forces on the faces the
// cut marked, a small cube that fractures from its crack tip through run_job, the shipped
// example and its --set fields and the refusals of bad crack fields (Paper IV Table IV itself is
// asserted by ThesisTargetsSlow.CrackCubeTableIV).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <utility>

#include "engine/api/crack_faces.h"
#include "engine/api/load_factory.h"
#include "engine/api/run_job.h"
#include "engine/io/job_schema.h"
#include "engine/io/overrides.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/loads/crack_pressure.h"
#include "engine/scene/scene_builder.h"
#include "engine/scene/scene_spec.h"

namespace brisance {
namespace {

using json = nlohmann::json;

json example() {
  std::ifstream in(std::string(BRISANCE_SOURCE_DIR) + "/examples/crack_cube.json");
  return json::parse(in);
}

/// The example shrunk to a second: a 1.2 mm cube of 0.1 mm particles (about 1700), crack
/// 0.6 mm deep and 0.6 mm wide, t_end 4 µs (the crack runs ~1 mm in that time at ~0.3 c_p).
json small_cube() {
  json job = example();
  job["scene"]["size_mm"] = 1.2;
  job["scene"]["crack"]["width_mm"] = 0.6;
  job["run"]["t_end_us"] = 4;
  return job;
}

Material material_of(const json& job) { return material_from_job(job["material"]); }

Vec3 sum_force(const ParticleStore& p, const std::vector<std::uint32_t>& ids) {
  Vec3 s;
  for (std::uint32_t i : ids) s += Vec3{p.fx[i], p.fy[i], p.fz[i]};
  return s;
}

void clear_forces(ParticleStore& p) {
  for (std::size_t i = 0; i < p.size(); ++i) p.fx[i] = p.fy[i] = p.fz[i] = 0;
}

void expect_refused(json job, const std::string& pointer) {
  try {
    validate_job(job);
    FAIL() << "accepted: " << job.dump();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), pointer) << e.what();
  }
}

TEST(CrackCubeJob, ExampleIsPaperIVsCube) {
  const json job = validate_job(example());
  EXPECT_EQ(job["scene"]["kind"], "crack_cube");
  EXPECT_EQ(job["scene"]["size_mm"], 3.0);
  EXPECT_EQ(job["scene"]["particle_diameter_mm"], 0.1);
  EXPECT_EQ(job["scene"]["packing"], "random");
  EXPECT_EQ(job["scene"]["crack"]["depth_fraction"], 0.5);
  EXPECT_EQ(job["load"]["kind"], "crack_pressure");
  EXPECT_EQ(job["load"]["P_app_MPa"], 5.0);
  EXPECT_EQ(job["load"]["duration_us"], 8.0);
  EXPECT_EQ(job["load"]["p0"], 0.0);
}

TEST(CrackCubeJob, DesignFieldsWorkWithSet) {
  json job = example();
  for (const char* set : {"load.p0=-0.1", "load.P_app_MPa=4", "scene.particle_diameter_mm=0.2",
                          "run.t_end_us=3"})
    apply_override(job, set);
  job = validate_job(job);
  EXPECT_EQ(job["load"]["p0"], -0.1);
  EXPECT_EQ(job["load"]["P_app_MPa"], 4.0);
  EXPECT_EQ(job["scene"]["particle_diameter_mm"], 0.2);
  EXPECT_EQ(job["run"]["t_end_us"], 3.0);
}

TEST(CrackCubeJob, FlankForceIsPAppTimesCrackAreaAndConfinementActsOnTopAndBottom) {
  json job = small_cube();
  job["load"]["p0"] = -0.1;
  job = validate_job(job);
  Model model = build_scene(job["scene"], material_of(job), 3);
  const SceneSpec spec = parse_scene(job["scene"]);
  const CrackGeometry& crack = *spec.crack;
  EXPECT_NEAR(crack.area_m2(), 0.6e-3 * 0.6e-3, 1e-18);
  const CrackCubeFaces faces = crack_cube_faces(model.particles, crack, 0.5 * spec.d_max_m());
  ASSERT_FALSE(faces.flank_a.particles.empty());
  ASSERT_FALSE(faces.flank_b.particles.empty());
  // The faces of the cube as packed: top/bottom about the whole 1.2 mm square.
  EXPECT_NEAR(faces.top.area_m2 / (1.2e-3 * 1.2e-3), 1.0, 0.05);
  EXPECT_NEAR(faces.bottom.area_m2 / (1.2e-3 * 1.2e-3), 1.0, 0.05);
  EXPECT_GT(faces.top.particles.size(), 40u);
  EXPECT_GT(faces.bottom.particles.size(), 40u);

  CrackPressureSettings s;
  s.P_app_Pa = 5e6;
  s.p0 = -0.1;
  CrackPressure load(s, faces);
  ParticleStore& p = model.particles;
  clear_forces(p);
  load.apply(1e-6, p);
  const double F = 5e6 * crack.area_m2();
  // Flanks share no particle with top and bottom in a 1.2 mm cube of 0.1 mm particles.
  EXPECT_NEAR(sum_force(p, faces.flank_a.particles).z / F, 1.0, 1e-9);   // upper flank up
  EXPECT_NEAR(sum_force(p, faces.flank_b.particles).z / -F, 1.0, 1e-9);  // lower flank down
  const double Fc = -0.1 * 5e6 * faces.top.area_m2;  // compression: inward, i.e. −z on top
  EXPECT_NEAR(sum_force(p, faces.top.particles).z / Fc, 1.0, 1e-9);
  EXPECT_NEAR(sum_force(p, faces.bottom.particles).z / -Fc, 1.0, 1e-9);
}

TEST(CrackCubeJob, LoadFactoryLoadsTheCrackOfTheJob) {
  json job = small_cube();
  job["load"]["P_app_MPa"] = 2.0;
  job = validate_job(job);
  Model model = build_scene(job["scene"], material_of(job), 1);
  Simulation sim(model, {.dt_s = 1e-9});
  add_job_loads(job, model, sim);
  sim.start();  // forces at t = 0: beams are at rest length, so only the loads push
  const CrackCubeFaces faces =
      crack_cube_faces(model.particles, *parse_scene(job["scene"]).crack, 0.5e-4);
  const double F = 2e6 * 0.6e-3 * 0.6e-3;
  EXPECT_NEAR(sum_force(model.particles, faces.flank_a.particles).z / F, 1.0, 1e-6);
  EXPECT_NEAR(sum_force(model.particles, faces.flank_b.particles).z / -F, 1.0, 1e-6);
}

TEST(CrackCubeJob, SmallCubeFracturesFromTheCrackTip) {
  const json job = validate_job(small_cube());
  Model model = build_scene(job["scene"], material_of(job), 1);
  const CrackGeometry crack = *parse_scene(job["scene"]).crack;
  std::set<std::pair<std::uint32_t, std::uint32_t>> before;
  for (std::size_t b = 0; b < model.beams.size(); ++b)
    before.insert({model.beams.i[b], model.beams.j[b]});
  Adjacency adj;
  adj.build(model.particles.size(), model.beams);
  const ContactParameters cp = ContactParameters::from(model.material, 1e-4);
  const double dt = 0.5 * stable_timestep(model, adj, cp.stiffness_N_m, cp.damping_ratio).dt_crit_s;
  Simulation sim(model, {.dt_s = dt});
  add_job_loads(job, model, sim);
  sim.start();
  while (sim.time_s() < 4e-6) sim.step();
  ASSERT_GT(sim.broken_beams(), 0u);
  for (std::size_t b = 0; b < model.beams.size(); ++b)
    if (model.beams.intact[b]) before.erase({model.beams.i[b], model.beams.j[b]});
  // `before` now holds the broken beams (compaction may have dropped some from the store).
  const ParticleStore& p = model.particles;
  std::size_t ahead = 0, behind = 0, near_plane_ahead = 0;
  for (const auto& [i, j] : before) {
    // Rest positions would be better, but at 4 µs the cube has moved far less than d.
    const double x = 0.5 * (p.px[i] + p.px[j]), z = 0.5 * (p.pz[i] + p.pz[j]);
    (x > crack.depth_m ? ahead : behind) += 1;
    if (x > crack.depth_m && std::abs(z - crack.plane_z_m) < 3e-4) ++near_plane_ahead;
  }
  std::printf("[small crack cube] %zu particles, %llu steps, broken %zu ahead of the tip "
              "(%zu within 0.3 mm of the plane), %zu behind\n",
              p.size(), static_cast<unsigned long long>(sim.steps()), ahead, near_plane_ahead,
              behind);
  // The crack grew past its tip, and mostly along its own plane.
  EXPECT_GT(ahead, 10u);
  EXPECT_GT(near_plane_ahead, ahead / 2);
}

TEST(CrackCubeJob, SmallCubeThroughRunJobBreaksIntoFragments) {
  json job = small_cube();
  job["run"]["t_end_us"] = 3;
  const json r = run_job(job, {});
  EXPECT_EQ(r["status"], "succeeded");
  EXPECT_GT(r["broken_beams"].get<std::uint64_t>(), 0u);
  EXPECT_GT(r["fragments"]["count"].get<std::uint64_t>(), 10u);
  EXPECT_GT(r["energy"]["external_work_J"].get<double>(), 0.0);
  // Paper IV's 3 mm cube stays one body at p0 = 0; this small one splits (largest ~0.5), as our
  // 3 mm cube does too: see the validation notes. Printed, not asserted.
  std::printf("[small crack cube via run_job] largest mass fraction %.3f, %llu fragments\n",
              r["fragments"]["largest_mass_fraction"].get<double>(),
              static_cast<unsigned long long>(r["fragments"]["count"].get<std::uint64_t>()));
}

TEST(CrackCubeJob, BadCrackFieldsAreRefusedNamingTheField) {
  json base = {{"scene", {{"kind", "crack_cube"}}}, {"load", {{"kind", "crack_pressure"}}}};
  json j = base;
  j["scene"]["crack"] = {{"depth_fraction", 1.0}};
  expect_refused(j, "/scene/crack/depth_fraction");
  j = base;
  j["scene"]["crack"] = {{"depth_fraction", 0.0}};
  expect_refused(j, "/scene/crack/depth_fraction");
  j = base;
  j["scene"]["crack"] = {{"width_mm", -1.0}};
  expect_refused(j, "/scene/crack/width_mm");
  j = base;
  j["scene"]["crack"] = {{"width_mm", "wide"}};
  expect_refused(j, "/scene/crack/width_mm");
  j = base;
  j["scene"]["crack"] = {{"opening_mm", 0.1}};
  expect_refused(j, "/scene/crack/opening_mm");
  j = base;
  j["scene"]["size_mm"] = -3.0;
  expect_refused(j, "/scene/size_mm");
  j = base;
  j["load"]["p0"] = -2.0;
  expect_refused(j, "/load/p0");
  j = base;
  j["load"]["P_app_MPa"] = 0.0;
  expect_refused(j, "/load/P_app_MPa");
  j = base;
  j["load"]["duration_us"] = -8.0;
  expect_refused(j, "/load/duration_us");
  j = base;
  j["load"]["returning_tensile"] = "yes";
  expect_refused(j, "/load/returning_tensile");
}

TEST(CrackCubeJob, CrackWiderThanTheCubeIsRefusedBeforeRunning) {
  json job = small_cube();
  job["scene"]["crack"]["width_mm"] = 2.0;
  try {
    run_job(job, {});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/scene/crack/width_mm") << e.what();
  }
}

TEST(CrackCubeJob, CrackPressureOnAPlainBoxIsRefused) {
  json job = small_cube();
  job["scene"]["kind"] = "box";
  job["scene"]["size_mm"] = 0.4;
  job["run"]["t_end_us"] = 0.01;
  expect_refused(job, "/load/kind");  // by validation alone, before any packing is built
  try {
    run_job(job, {});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/load/kind") << e.what();
    EXPECT_NE(std::string(e.what()).find("crack_cube"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace brisance
