#pragma once
// What a job will cost, estimated before it runs, so a service can refuse work beyond its
// budget at submission instead of discovering it hours later: the scene's size (from
// estimate_scene, no packing), the peak memory of one replica, and the number of time steps.
// The steps come from the critical time step of a small patch of the same packing, particle
// sizes and material, bounded by the same Lanczos iteration as the run: the largest beam
// frequency is a local property of the lattice, so a patch of a few hundred particles gives
// the time step of any scene built from it (tests/api compare it with full scenes).
#include <cstdint>

#include <nlohmann/json.hpp>

#include "engine/scene/scene_builder.h"

namespace brisance {

struct WorkEstimate {
  std::uint64_t particles = 0, beams = 0;
  double memory_bytes = 0;    ///< peak of one replica (replicas run one after another)
  double dt_s = 0;            ///< run.dt_safety × the patch's critical time step
  double steps = 0;           ///< per replica, run.t_end_us / dt
  int replicas = 1;
  double particle_steps = 0;  ///< particles × steps × replicas
};

/// `job` is a validated job (defaults filled). Throws InputError like build_scene.
WorkEstimate estimate_work(const nlohmann::json& job);

/// Peak bytes of a run of a scene of this size (particle arrays, beams, the kernel's
/// adjacency, contact lists and the scene builder's temporaries).
double estimate_run_bytes(const SceneEstimate& e);

}  // namespace brisance
