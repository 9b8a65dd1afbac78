#pragma once
// The leapfrog's particle updates over a block of particles, vectorized: the drift (positions by
// Δt·v, orientations by q ← exp(Δt ω) ⊗ q, renormalized) and the half kick of undamped
// particles. Every lane gives the bits of the scalar form: the same arithmetic, no FMA
// contraction.
#include <cstddef>

#include "engine/model/particle_store.h"

namespace brisance {

/// Drifts particles [b0, b1) by dt with their current velocities, in short lane chunks (the
/// orientation's renormalization divides four times per particle).
void drift_particles(ParticleStore& p, std::size_t b0, std::size_t b1, double dt);

/// Half kick v += h·f/m, ω += h·T/I of particles [b0, b1) without mass or bond damping. A
/// particle of zero inverse mass and inertia is held at rest; zero inverse mass alone zeroes v
/// before the kick (and likewise ω), as the damped kick does.
void undamped_half_kicks(ParticleStore& p, std::size_t b0, std::size_t b1, double h);

}  // namespace brisance
