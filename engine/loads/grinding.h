#pragma once
// Grinding (seed Paper II Fig. 4c–d): "a compression along the cylindrical axis, as well as a
// tangential torsion force acting clockwise around the axis", loads "similar" to inflation,
// i.e. per unit mass and growing linearly in time on every particle. Our reading:
//   axial:      F_z = −m · axial_rate · (t − t_start) · sign(z − z_mid)   (towards the mid-plane),
//   tangential: F   = −m · tangential_rate · (t − t_start) · θ̂ · h(z)     (θ̂ = e_z × r̂),
// from the axis through (axis_x, axis_y). Torsion opposite_halves (default): h = +1 above the
// mid-plane (clockwise seen from +z), −κ below it, κ = Σ_above m ρ / Σ_below m ρ (initial
// positions) so that the load has no net torque about the axis: the halves twist against each
// other and shear along the mid-plane, where the axial force presses them together — the
// shear-crack-then-crushing of Paper II ("at first a few shear cracks are formed ... and
// thereafter the grinding proceeds by crushing fragments within shear zones"). Torsion uniform
// (h = 1 everywhere, the earlier reading) has a net torque: the whole body spins up and hoop
// tension peels its surface. Particles on the mid-plane (|z − z_mid| < 1e-9 of the length) get
// no axial force and, with opposite halves, no torsion. Work: trapezoidal, O(particles)/step.
#include <cstdint>
#include <limits>
#include <vector>

#include "engine/kernel/load.h"
#include "engine/loads/work_meter.h"

namespace brisance {

enum class GrindingTorsion { opposite_halves, uniform };

struct GrindingSettings {
  double axis_x_m = 0, axis_y_m = 0;
  double z_mid_m =
      std::numeric_limits<double>::quiet_NaN();  ///< NaN: middle of the particles' z extent
  double axial_rate_m_per_s3 = 1e9;
  double tangential_rate_m_per_s3 = 1e9;
  double t_start_s = 0;
  GrindingTorsion torsion = GrindingTorsion::opposite_halves;
};

class Grinding : public Load {
 public:
  Grinding(const ParticleStore& p, const GrindingSettings& s);
  void apply(double t_s, ParticleStore& p) override;
  double work_J() const override { return work_.work_J(); }
  ExactSum work() const override { return work_.work(); }
  void renumber(const ParticleRenumbering& r, const Model&) override {
    const std::vector<std::size_t> kept = r.apply(particles_);
    keep_entries(mass_kg_, kept);
    work_.keep(kept);
  }
  void save_state(StateWriter& out) const override { work_.save_state(out); }
  void restore_state(StateReader& in) override { work_.restore_state(in); }
  double z_mid_m() const { return s_.z_mid_m; }
  /// Torsion weight of the lower half (κ above; 1 for uniform torsion).
  double lower_half_weight() const { return lower_weight_; }

 private:
  GrindingSettings s_;
  double z_tol_m_ = 0;
  double lower_weight_ = 1;
  std::vector<std::uint32_t> particles_;
  std::vector<double> mass_kg_;
  WorkMeter work_;
};

}  // namespace brisance
