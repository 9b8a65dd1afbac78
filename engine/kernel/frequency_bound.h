#pragma once
// A guaranteed upper bound of the beams' highest angular frequency, ω_max² = λ_max(M^(-1/2) K
// M^(-1/2)), by the block Gershgorin theorem for symmetric matrices (Feingold & Varga, Pacific
// J. Math. 12 (1962) 1241): with A = M^(-1/2) K M^(-1/2) cut into 6 × 6 blocks, one per particle
// (translation, rotation),
//     λ_max(A) ≤ max_i [ λ_max(A_ii) + Σ_{j≠i} ‖A_ij‖₂ ].
// A_ii sums the end blocks of particle i's beams (turned into the world frame); a beam's
// coupling block A_ij splits, in the beam's own frame, into the axial and torsion terms and two
// 2 × 2 bending blocks, so its norm is exact in closed form. One pass over the beams in fixed
// particle blocks, no iteration: the bound holds for any scene, where a Lanczos estimate
// approaches λ_max from below. The stable time step uses it to skip Lanczos when the contact
// bound is stiffer anyway (engine/kernel/stable_timestep.h).
#include <functional>

#include "engine/model/model.h"

namespace brisance {

/// √ of the block Gershgorin bound of the intact beams' M⁻¹K, rad/s (0 without intact beams).
/// Fixed particles (zero inverse mass or inertia) drop out of the operator, as in Lanczos.
/// `poll(done fraction)` is called between rounds of blocks, from the calling thread (progress,
/// and a cancel may throw from it).
double beam_frequency_bound_rad_s(const Model& m, const Adjacency& adj,
                                  const std::function<void(double)>& poll = {});

}  // namespace brisance
