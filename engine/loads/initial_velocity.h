#pragma once
// Initial conditions that set velocities rather than apply forces.
#include "engine/model/particle_store.h"

namespace brisance {

/// Uniform expansion about the centroid: v = rate · (x − centroid). A block stretched this way
/// fails in tension everywhere at once, the simplest fragmentation test (Grady's expanding body).
void set_expansion_velocity(ParticleStore& p, double strain_rate_per_s);

}  // namespace brisance
