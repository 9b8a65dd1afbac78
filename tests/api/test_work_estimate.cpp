// The submission-time work estimate against what a run actually does: the patch's critical
// time step against the full scene's (same Lanczos bound), and the step and particle counts
// against a real run's.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/api/run_job.h"
#include "engine/api/work_estimate.h"
#include "engine/io/job_schema.h"

namespace brisance {
namespace {

using json = nlohmann::json;

/// A job that only builds its scene and takes a handful of steps.
json short_job(json scene, json material = json::object()) {
  return validate_job({{"scene", std::move(scene)}, {"material", std::move(material)},
                       {"load", {{"kind", "expansion"}}}, {"run", {{"t_end_us", 0.05}}}});
}

TEST(WorkEstimate, PatchTimeStepMatchesTheFullScene) {
  const std::vector<json> scenes = {
      {{"kind", "box"}, {"size_mm", 2.0}, {"particle_diameter_mm", 0.1}, {"packing", "fcc"}},
      {{"kind", "box"}, {"size_mm", 1.5}, {"particle_diameter_mm", 0.1}, {"packing", "random"}},
      {{"kind", "box"}, {"size_mm", 1.5}, {"particle_diameter_mm", 0.1}, {"packing", "random"},
       {"particle_diameter_2_mm", 0.06}, {"fraction_2", 0.5}},
      {{"kind", "cylinder"}, {"diameter_mm", 2.0}, {"length_mm", 2.0}, {"particle_diameter_mm", 0.1}},
      {{"kind", "disk"}, {"diameter_mm", 4.0}, {"particle_diameter_mm", 0.1}},
  };
  // With the default contact stiffness the contact bound sets dt; softer contacts leave it to
  // the beams' Lanczos bound, which the patch must then reproduce.
  std::vector<json> jobs;
  for (const json& scene : scenes) {
    jobs.push_back(short_job(scene));
    jobs.push_back(short_job(scene, {{"contact_stiffness_factor", 0.01}}));
  }
  for (const json& job : jobs) {
    const json& scene = job["scene"];
    const WorkEstimate w = estimate_work(job);
    const json result = run_job(job);
    const double dt_crit = result["dt_crit_s"].get<double>();
    const double dt_safety = job["run"]["dt_safety"].get<double>();
    const double ratio = w.dt_s / (dt_safety * dt_crit);
    std::printf("[ measure  ] %s %s, contacts %.2g: patch dt / full dt = %.4f (%s bound)\n",
                scene["kind"].get<std::string>().c_str(), scene["packing"].get<std::string>().c_str(),
                job["material"]["contact_stiffness_factor"].get<double>(), ratio,
                result["stable_timestep"]["omega_beams_rad_s"].get<double>() >
                        result["stable_timestep"]["omega_contact_rad_s"].get<double>()
                    ? "beam"
                    : "contact");
    // A patch misses the rare stiffest spots of a large random packing, so its step is at most
    // slightly longer; never shorter by more than the Lanczos tolerance.
    EXPECT_GT(ratio, 0.97) << job.dump();
    EXPECT_LT(ratio, 1.15) << job.dump();
    const auto particles = result["replicas"][0]["particles"].get<double>();
    EXPECT_NEAR(double(w.particles) / particles, 1.0, 0.25) << scene.dump();
    EXPECT_NEAR(w.steps / result["replicas"][0]["steps"].get<double>(), 1.0, 0.2) << scene.dump();
  }
}

TEST(WorkEstimate, ParticleStepsMultiplyParticlesStepsAndReplicas) {
  json job = short_job({{"kind", "box"}, {"size_mm", 1.0}, {"particle_diameter_mm", 0.1}});
  job["run"]["t_end_us"] = 2.0;
  const WorkEstimate one = estimate_work(job);
  job["replicas"] = 3;
  job["run"]["t_end_us"] = 20.0;
  const WorkEstimate more = estimate_work(job);
  EXPECT_DOUBLE_EQ(more.particle_steps, double(more.particles) * more.steps * 3);
  EXPECT_NEAR(more.steps / one.steps, 10.0, 0.2);
  EXPECT_GT(one.memory_bytes, 0);
}

}  // namespace
}  // namespace brisance
