#pragma once
// Bond damping: the C·ṙ_ij term of the equation of motion (seed Eq. 2.25/2.26, Paper I Eq. 4),
// a dashpot on the relative velocity of the two ends of each intact beam, rotations included.
//
// What is damped is the beam's deformation rate, not the raw velocity difference: the relative
// translational velocity less the part a rigid rotation produces, u = (v_j − v_i) − ω̄ × d with
// d = x_j − x_i and ω̄ = (ω_i + ω_j)/2, and the relative angular velocity Δω = ω_j − ω_i. Both
// vanish for any rigid motion of the pair, so a spinning or flying fragment is not slowed (the
// beams are co-rotational for the same reason), and between them they cover the beam's six
// deformation modes: u·e the stretch rate, u ⊥ e the shear (S-shaped bending) rate, Δω the
// twist and antisymmetric bending rates. (The raw difference v_j − v_i, as in HiDEM's public
// code, would brake every rigid rotation.)
//
// Coefficients: c = γ·μ with μ = m_i m_j/(m_i + m_j), c_r = γ·I_i I_j/(I_i + I_j), γ the
// material's bond_damping_per_s. An isolated pair's relative velocity thus decays as e^{−γt}
// without the beam's stiffness, and its stretch and twist oscillations as e^{−γt/2} with it.
//
// Loads: F_i = c·u (F_j = −F_i), τ_i = ½c·d × u + c_r·Δω, τ_j = ½c·d × u − c_r·Δω. They keep
// linear and angular momentum, and their power at the velocities they were computed from is
// −(c|u|² + c_r|Δω|²) ≤ 0: they only ever dissipate.
#include <cstdint>
#include <vector>

#include "engine/common/vec3.h"
#include "engine/model/model.h"

namespace brisance {

/// Damping loads of one beam: force on end i (end j gets the opposite), torques on both ends.
struct BondDampingLoads {
  Vec3 force_i, torque_i, torque_j;
};

/// d = x_j − x_i, dv = v_j − v_i; c, c_r the translational and rotational coefficients.
/// Branch-free and written without FMA-prone reassociation, so the chunked (vectorized) and the
/// scalar beam passes give the same bits.
inline BondDampingLoads bond_damping_loads(const Vec3& d, const Vec3& dv, const Vec3& wi,
                                           const Vec3& wj, double c, double c_r) {
  const Vec3 w_mean = 0.5 * (wi + wj);
  const Vec3 u = dv - cross(w_mean, d);
  const Vec3 dw = wj - wi;
  const Vec3 f = c * u;
  const Vec3 shear_couple = 0.5 * cross(d, f);
  const Vec3 spin = c_r * dw;
  return {f, shear_couple + spin, shear_couple - spin};
}

/// γ·μ for inverse masses (or inverse inertias) im_i, im_j. Zero when both ends are fixed
/// (im = 0): their velocities are held at zero, and the division stays finite.
inline double bond_damping_coefficient(double gamma_per_s, double im_i, double im_j) {
  const double sum = im_i + im_j;
  return static_cast<double>(sum != 0.0) * gamma_per_s / (sum + static_cast<double>(sum == 0.0));
}

/// Per-particle sums of the bond damping loads of the last beam pass (a part of the particles'
/// total force and torque, kept apart so the integrator can book the work they do).
struct BondDampingSums {
  std::vector<double> fx, fy, fz, tx, ty, tz;
  void resize(std::size_t n);
};

/// Work of the damping loads in one half kick of particle i that moved the velocity from
/// (v0, w0) to (v1, w1): exactly the impulse times the mean velocity, J (negative: dissipated).
inline double bond_damping_kick_work_J(const BondDampingSums& s, std::size_t i, double h,
                                       const Vec3& v0, const Vec3& w0, const Vec3& v1,
                                       const Vec3& w1) {
  return 0.5 * h *
         (s.fx[i] * (v0.x + v1.x) + s.fy[i] * (v0.y + v1.y) + s.fz[i] * (v0.z + v1.z) +
          s.tx[i] * (w0.x + w1.x) + s.ty[i] * (w0.y + w1.y) + s.tz[i] * (w0.z + w1.z));
}

/// The linear damping operator of all intact beams around the rest state: y = C x, x and y
/// holding 6 values per particle (velocity, angular velocity). For the stability limit.
void apply_bond_damping(const Model& m, const Adjacency& adj, const std::vector<double>& x,
                        std::vector<double>& y);

}  // namespace brisance
