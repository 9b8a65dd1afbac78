#pragma once
// Whole-body rotation of a ground cylinder (Paper II Fig. 4c–d): a grinding load should shear the
// body, not spin it. The mean angular velocity about the axis of a set of particles is
// ω = L_z / I_z, L_z = Σ m (x v_y − y v_x) + I ω_z and I_z = Σ m ρ² + I (about the axis through
// (axis_x, axis_y)); reported for the whole body and for the halves above and below the
// mid-plane, with the rim speed ω·R_max and the spin ratio |ω_body| / ½(|ω_upper| + |ω_lower|)
// (0: the halves counter-rotate and the body does not turn; 1: a rigid spin).
#include <nlohmann/json.hpp>

#include "engine/model/particle_store.h"

namespace brisance {

struct BodySpin {
  double body_rad_s = 0, upper_rad_s = 0, lower_rad_s = 0;
  double rim_speed_m_s = 0;  ///< |ω_body| × the largest particle distance from the axis
  double spin_ratio = 0;
  nlohmann::json to_json() const;
};

/// `z_mid_m`: the plane between the halves (the grinding load's mid-plane).
BodySpin body_spin(const ParticleStore& p, double axis_x_m, double axis_y_m, double z_mid_m);

/// The grinding load's mid-plane: the middle of the particles' z extent (spheres included).
double z_extent_mid_m(const ParticleStore& p);

}  // namespace brisance
