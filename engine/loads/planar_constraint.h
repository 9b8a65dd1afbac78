#pragma once
// Holds a one-layer slab in its plane z = const (the disk scene, Paper I's FEM disks): each
// step it removes the out-of-plane force f_z and the in-plane torque components τ_x, τ_y, and
// zeroes v_z, ω_x, ω_y. What is left is in-plane translation and rotation about z only.
//
// Why a Load and not a kernel constraint: the kernel applies the loads last in each force pass
// (beams → contacts → loads, engine/kernel/simulation.cpp), so a Load added after every other
// load sees the complete force and torque of the step, and the second half kick then adds no
// out-of-plane velocity; the kernel itself stays free of scene-specific rules. It must be the
// LAST load added (add_job_loads does so), or a later load's out-of-plane part would leak.
// Why it is needed at all: a flat frame under in-plane loads stays flat by symmetry, but a layer
// of spheres crushed in its plane is unstable out of it (buckling) and round-off seeds that;
// FEM disks have no such mode either.
// work_J(): minus the kinetic energy removed by zeroing velocities (zero while the slab stays
// flat: the removed force then does no work, since v_z = 0).
#include <limits>

#include "engine/kernel/load.h"
#include "engine/model/model.h"

namespace brisance {

class PlanarConstraint : public Load {
 public:
  void apply(double t_s, ParticleStore& p) override;
  double work_J() const override { return work_.value(); }
  ExactSum work() const override { return work_; }
  void renumber(const ParticleRenumbering&, const Model& m) override {
    begin_ = m.owned_begin();
    end_ = m.owned_end();
  }
  void save_state(StateWriter& out) const override { out.put(work_); }
  void restore_state(StateReader& in) override { in.get(work_); }

 private:
  // The particles held: all of the store, or a rank's owned range (whole blocks of kBlock).
  std::size_t begin_ = 0, end_ = std::numeric_limits<std::size_t>::max();
  ExactSum work_;  // the removed kinetic energy is summed per block of particles, then exactly
};

/// Long-wave P speed of an in-plane (2D) beam network from affine deformation:
/// c_p² = Σ_b L0² (3 k_n/8 + k_t/8) / Σ m, k_n = EA/L0, k_t = 12EI/L0³ (the 2D angular averages
/// ⟨n_x⁴⟩ = 3/8, ⟨n_x² n_y²⟩ = 1/8 in place of 3D's 1/5 and 1/15 in lattice_p_wave_speed_m_s).
/// For a triangular layer with w = d this is √(3/2) times the 3D formula's value, so a quiet
/// mantle matched with the 3D speed would reflect about 10 % of a wave.
double in_plane_p_wave_speed_m_s(const Model& m);

}  // namespace brisance
