#pragma once
// Beams of a freshly built scene (all orientations identity).
#include <cstdint>

#include "engine/common/stage_monitor.h"
#include "engine/model/beam_store.h"
#include "engine/model/particle_store.h"

namespace brisance {

/// Adds a beam for every pair closer than (r_i + r_j)(1 + tolerance) (plus 1e-9 relative, so that
/// touching pairs bond at tolerance 0), found with a cell grid;
/// i < j, rest length = current distance, rest direction = unit chord i → j, sorted by (i, j).
/// Fixed blocks of particles are searched in parallel (oneTBB) and their beams appended in
/// block order, so the store is the same for any thread count. `monitor` hears stage "beams".
void add_bonds(const ParticleStore& particles, double tolerance, BeamStore& beams,
               const StageMonitor& monitor = {});

/// Gives round(fraction · beams) beams, chosen uniformly with the seed, the stiffness factor
/// `weak_stiffness`. Returns how many.
std::size_t choose_weak_beams(BeamStore& beams, double fraction, double weak_stiffness,
                              std::uint64_t seed);

}  // namespace brisance
