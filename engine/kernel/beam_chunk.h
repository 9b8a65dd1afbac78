#pragma once
// The vectorized core of the beam pass: the loads of up to kBeamChunk beams at once, into small
// per-lane arrays, computed branch-free under `omp simd`. The caller adds them to the particles
// in beam order (scalar), so the vector width never changes a sum. No FMA contraction is used,
// so every lane gives the bits of the scalar code in beam_forces.h.
#include <cstddef>
#include <cstdint>

#include "engine/model/model.h"

namespace brisance {

inline constexpr int kBeamChunk = 32;

/// What a lane holds after compute_beam_chunk.
enum BeamLaneState : std::int32_t {
  kLaneWasBroken = 0,  ///< beam not intact: loads are meaningless, skip them
  kLaneLoaded = 1,     ///< intact and holding: loads are valid
  kLaneBreaksNow = 2,  ///< intact but past the fracture threshold: skip its loads
};

struct BeamChunk {
  double fx[kBeamChunk], fy[kBeamChunk], fz[kBeamChunk];     ///< force on end i
  double tix[kBeamChunk], tiy[kBeamChunk], tiz[kBeamChunk];  ///< torque on end i
  double tjx[kBeamChunk], tjy[kBeamChunk], tjz[kBeamChunk];  ///< torque on end j
  std::int32_t state[kBeamChunk];                             ///< BeamLaneState
};

/// The bond damping part of a damped chunk's loads (already included in BeamChunk's totals).
struct BeamChunkDamping {
  double fx[kBeamChunk], fy[kBeamChunk], fz[kBeamChunk];
  double tix[kBeamChunk], tiy[kBeamChunk], tiz[kBeamChunk];
  double tjx[kBeamChunk], tjy[kBeamChunk], tjz[kBeamChunk];
};

/// Raw views of the arrays the beam loop reads, and the pass constants. Borrowed, not owned.
struct BeamChunkInput {
  const double *px, *py, *pz, *qw, *qx, *qy, *qz;
  const std::uint32_t *bi, *bj;
  const double *rest_length, *ax, *ay, *az;
  const float* stiffness_factor;
  const std::uint8_t* intact;
  double EA, EI, GIc, bending_factor, eps_crit;  ///< eps_crit = ∞ when fracture is off
  // Bond damping (bond_damping.h); read only when bond_damping_per_s > 0.
  const double *vx, *vy, *vz, *wx, *wy, *wz, *inv_mass, *inv_inertia;
  double bond_damping_per_s;
  /// The section's factors apart, for the elastic energy with beam_stiffness's rounding.
  double E, G, A, I, Ic;
  BeamChunkInput(const Model& m, bool allow_fracture);
};

/// Fills lanes c < count for beam ids[c], or beam k0 + c when ids is null. count ≤ kBeamChunk.
/// Undamped material only (bond_damping_per_s = 0).
void compute_beam_chunk(const BeamChunkInput& in, const std::uint32_t* ids, std::size_t k0,
                        int count, BeamChunk& out);

/// compute_beam_chunk, and energy_J[c] = lane c's elastic energy from the same deformation
/// (broken or not; the bits of beam_energy_J with beam_stiffness, lane by lane).
void compute_beam_chunk_with_energy(const BeamChunkInput& in, const std::uint32_t* ids,
                                    std::size_t k0, int count, BeamChunk& out, double* energy_J);

/// The same with bond damping: `out` holds elastic plus damping loads, `damping` their damping
/// part.
void compute_damped_beam_chunk(const BeamChunkInput& in, const std::uint32_t* ids, std::size_t k0,
                               int count, BeamChunk& out, BeamChunkDamping& damping);

}  // namespace brisance
