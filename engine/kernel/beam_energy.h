#pragma once
// The beams' elastic energy chunk by chunk, for the beam pass of a step whose energy account is
// asked for (the account then needs no pass of its own over the beams).
#include <cstddef>
#include <cstdint>

#include "engine/model/model.h"

namespace brisance {

/// energy_J[c] = the elastic energy of beam ids[c] (or k0 + c when ids is null), c < count ≤
/// kBeamChunk, from the current positions and orientations, broken or not: the bits of
/// beam_energy_J(beam_deformation(...), L0, beam_stiffness(...)), lane by lane.
void beam_chunk_energies(const Model& m, const std::uint32_t* ids, std::size_t k0, int count,
                         double* energy_J);

}  // namespace brisance
