#pragma once
// A small job built as run_job builds it (scene, loads, time step), for the tests that compare a
// run split over the MPI ranks with the same run on one process, and the check that two runs'
// energy accounts agree to the bit.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "engine/api/load_factory.h"
#include "engine/api/run_job.h"
#include "engine/io/job_schema.h"
#include "engine/io/json_file.h"
#include "engine/io/overrides.h"
#include "engine/kernel/energy.h"
#include "engine/kernel/simulation.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/scene/scene_builder.h"

namespace brisance::test {

struct JobSetup {
  nlohmann::json job;
  Model model;
  SimulationSettings settings;
};

/// The example job `name` with the dotted-path overrides `sets`, built for a run.
inline JobSetup job_setup(const char* name, const std::vector<std::string>& sets) {
  JobSetup s;
  nlohmann::json job = read_json_file(std::string(BRISANCE_SOURCE_DIR) + "/examples/" + name);
  for (const auto& a : sets) apply_override(job, a);
  s.job = validate_job(job);
  SceneSummary summary;
  const Material material = material_from_job(s.job["material"]);
  s.model = build_scene(s.job["scene"], material, s.job["seed"].get<std::uint64_t>(), &summary);
  Adjacency adj;
  adj.build(s.model.particles.size(), s.model.beams);
  const ContactParameters cp = ContactParameters::from(material, summary.d_min_m);
  const StableTimestep dt = stable_timestep(s.model, adj, cp.stiffness_N_m, cp.damping_ratio);
  s.settings.dt_s = s.job["run"]["dt_safety"].get<double>() * dt.dt_crit_s;
  s.settings.neighbor_skin_m =
      s.job["run"]["neighbor_skin_fraction"].get<double>() * summary.d_min_m;
  s.settings.compact_every_steps = s.job["run"]["compact_every_steps"].get<int>();
  return s;
}

/// Every account of `a` and `b` equal to the bit (gtest failures name the account and step).
inline void expect_same_energy(const EnergyAccount& a, const EnergyAccount& b, std::uint64_t step) {
  EXPECT_EQ(a.kinetic_translational_J, b.kinetic_translational_J) << "step " << step;
  EXPECT_EQ(a.kinetic_rotational_J, b.kinetic_rotational_J) << "step " << step;
  EXPECT_EQ(a.beam_elastic_J, b.beam_elastic_J) << "step " << step;
  EXPECT_EQ(a.contact_J, b.contact_J) << "step " << step;
  EXPECT_EQ(a.damping_dissipated_J, b.damping_dissipated_J) << "step " << step;
  EXPECT_EQ(a.bond_damping_dissipated_J, b.bond_damping_dissipated_J) << "step " << step;
  EXPECT_EQ(a.contact_dissipated_J, b.contact_dissipated_J) << "step " << step;
  EXPECT_EQ(a.broken_beams_J, b.broken_beams_J) << "step " << step;
  EXPECT_EQ(a.external_work_J, b.external_work_J) << "step " << step;
  EXPECT_EQ(a.contact_onset_J, b.contact_onset_J) << "step " << step;
  EXPECT_EQ(a.balance_error, b.balance_error) << "step " << step;
}

}  // namespace brisance::test
