#pragma once
// Critical time step Δt_crit = 2/ω_max of the leapfrog (DESIGN §3.5). ω_max² is the largest
// eigenvalue of M⁻¹K for the intact beams, found by Lanczos iteration on the symmetric
// M^(-1/2) K M^(-1/2) (matrix-free, through apply_linear_stiffness), and compared with the
// stiffest contact mode, and shortened for the bond damping's fastest decay rate.
#include <cstdint>

#include "engine/model/model.h"

namespace brisance {

struct StableTimestep {
  double dt_crit_s = 0;
  double omega_beams_rad_s = 0;    ///< from Lanczos
  double omega_contact_rad_s = 0;  ///< bound for a freed particle with 6 contacts
  /// Largest eigenvalue of M⁻¹C for the bond damping C (Lanczos; 0 without bond damping), 1/s.
  /// It shortens dt_crit below 2/ω_max (see stable_timestep.cpp).
  double bond_damping_rate_per_s = 0;
  int lanczos_iterations = 0;
};

StableTimestep stable_timestep(const Model& m, const Adjacency& adj, double contact_stiffness_N_m,
                               int max_iterations = 80, std::uint64_t seed = 12345);

}  // namespace brisance
