#pragma once
// Packing fraction of a built scene, measured where the boundary does not bias it.
#include <cstdint>

#include "engine/model/particle_store.h"
#include "engine/scene/domain.h"

namespace brisance {

struct PackingFraction {
  double interior = 0;          ///< solid fraction of the region deeper than `interior_depth_m`
  double global = 0;            ///< particle volume / domain volume (includes the boundary deficit)
  double interior_depth_m = 0;  ///< 0 if the domain was too thin and the whole was sampled
};

/// Monte-Carlo estimate: `samples` points uniform in the region deeper than 2·d_max (seeded, so
/// repeatable; standard error ≈ 0.5/√samples), each tested against the spheres near it.
PackingFraction measure_packing_fraction(const ParticleStore& particles, const Domain& domain,
                                         double d_max_m, std::uint64_t seed,
                                         std::size_t samples = 100000);

}  // namespace brisance
