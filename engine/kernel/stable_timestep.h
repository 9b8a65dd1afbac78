#pragma once
// Critical time step Δt_crit = 2/ω_max of the leapfrog (DESIGN §3.5): the larger of the beams'
// ω_max and the stiffest contact mode, shortened for the bond damping's fastest decay rate.
// The contact mode is a freed particle pressed by six neighbours of equal mass (Gershgorin,
// ω² ≤ 12 k_n/m, no dashpot). The beams' ω_max² is the largest eigenvalue of M⁻¹K for the intact
// beams, found by Lanczos iteration on the symmetric M^(-1/2) K M^(-1/2) (matrix-free, through
// apply_linear_stiffness). A guaranteed upper bound of it comes first
// (engine/kernel/frequency_bound.h, one pass): when even that bound lies below the contact
// mode, the contact mode sets Δt_crit and the beams' Lanczos is not needed.
//
// A crushed zone is stiffer than the six-neighbour mode: equal spheres that have lost every
// beam, each pressing on twelve neighbours (FCC, the densest packing), oscillate at up to
// ω² = 8 k_n/m at the zone-boundary wave vector, and the stiffness-proportional dashpot damps
// that mode with ζ_c = ζ·ω/√(2k_n/m) = 2ζ; an explicit dashpot lowers the leapfrog's limit to
// ω·Δt < 2(√(1 + ζ_c²) − ζ_c) (the Jury conditions of the damped recurrence), so the mode
// enters as ω_eff = ω/(√(1 + ζ_c²) − ζ_c). At restitution 0.5 that is 1.24× the six-neighbour
// bound: a confined crushed FCC cluster diverges between 0.8 and 0.85 Δt_crit and is stable up
// to 2/ω_eff (bench/speed_accuracy, `sa_driver crushed`). Δt_crit keeps the six-neighbour mode
// (the default run.dt_safety 0.5 lies below both, and the seed scenes' results are calibrated
// with it); the crushed zone's limit is reported beside it, and a run above it is warned.
#include <cstdint>

#include "engine/common/stage_monitor.h"
#include "engine/model/model.h"

namespace brisance {

struct StableTimestep {
  double dt_crit_s = 0;
  /// The beams' ω_max that was used: the Lanczos estimate, or the bound when Lanczos was skipped.
  double omega_beams_rad_s = 0;
  double omega_beams_bound_rad_s = 0;  ///< block Gershgorin upper bound of the beams' ω_max
  double omega_contact_rad_s = 0;  ///< the six-neighbour contact mode √(12 k_n/m_min)
  /// The crushed zone's contact mode with its dashpot, ω_eff = √(8 k_n/m_min)/(√(1+ζ_c²) − ζ_c):
  /// a step above 2/ω_eff may let a densely crushed region diverge.
  double omega_crushed_zone_rad_s = 0;
  /// Largest eigenvalue of M⁻¹C for the bond damping C (Lanczos; 0 without bond damping), 1/s.
  /// It shortens dt_crit below 2/ω_max (see stable_timestep.cpp).
  double bond_damping_rate_per_s = 0;
  int lanczos_iterations = 0;  ///< the beams' Lanczos; 0: skipped (contact mode above the bound)
};

/// `contact_damping_ratio`: the contact dashpot's ζ (ContactParameters::damping_ratio; 0: no
/// dashpot). `monitor` hears stage "timestep" and may cancel (Cancelled).
StableTimestep stable_timestep(const Model& m, const Adjacency& adj, double contact_stiffness_N_m,
                               double contact_damping_ratio = 0, const StageMonitor& monitor = {},
                               int max_iterations = 80, std::uint64_t seed = 12345);

}  // namespace brisance
