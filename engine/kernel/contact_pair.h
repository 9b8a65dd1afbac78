#pragma once
// The load one contact partner j puts on particle i (DESIGN §3.4): linear normal spring, dashpot
// tuned to the restitution coefficient, regularized Coulomb friction. Shared by the contact
// pass and by the tests' reference search, so both evaluate exactly the same arithmetic.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "engine/common/vec3.h"
#include "engine/kernel/contacts.h"
#include "engine/model/particle_store.h"

namespace brisance {

struct PairLoad {
  Vec3 force_i, torque_i;
  Vec3 dissipative_force_i, dissipative_torque_i;  ///< the dashpot and friction part
  double power_W = 0, energy_J = 0;
  bool touching = false;
};

/// True when pair_load(p, c, i, j) surely finds i and j apart, decided without its square root
/// or its set-up, for the many list entries (two thirds in a fracturing run) that are near but
/// not touching. (dx, dy, dz) is p[j] − p[i] and r_sum r_i + r_j, computed as pair_load does.
/// Exact: rounding makes fl(r_sum²)·(1 + 1e-12) larger than the true r_sum², so d² above it
/// means √d² > r_sum, hence fl(√d²) >= r_sum (r_sum is a double, rounding is monotone) and
/// pair_load's overlap r_sum − dist is <= 0. Pairs closer than that take the full evaluation.
inline bool surely_apart(double dx, double dy, double dz, double r_sum) {
  return dx * dx + dy * dy + dz * dz > r_sum * r_sum * (1.0 + 1e-12);
}

/// Load of the pair (i, j) on i; `touching` is false (and the load zero) when they do not overlap.
[[gnu::always_inline]] inline PairLoad pair_load(const ParticleStore& p, const ContactParameters& c, std::uint32_t i,
                          std::uint32_t j) {
  PairLoad out;
  const Vec3 d{p.px[j] - p.px[i], p.py[j] - p.py[i], p.pz[j] - p.pz[i]};
  const double dist = norm(d);
  const double overlap = p.radius[i] + p.radius[j] - dist;
  if (overlap <= 0 || dist <= 0) return out;
  out.touching = true;
  const Vec3 n = (1.0 / dist) * d;  // from i to j
  const double mi = p.inv_mass[i] > 0 ? 1.0 / p.inv_mass[i] : 0.0;
  const double mj = p.inv_mass[j] > 0 ? 1.0 / p.inv_mass[j] : 0.0;
  const double m_eff = (mi > 0 && mj > 0) ? mi * mj / (mi + mj) : std::max(mi, mj);
  const double cn = 2.0 * c.damping_ratio * std::sqrt(c.stiffness_N_m * m_eff);
  // Velocity of j's contact point relative to i's.
  const Vec3 vrel = p.velocity(j) - p.velocity(i) -
                    cross(p.angular_velocity(j), p.radius[j] * n) -
                    cross(p.angular_velocity(i), p.radius[i] * n);
  const double vn = dot(vrel, n);
  // Unclamped linear spring–dashpot: its rebound coefficient is exactly the configured one.
  const double fn = c.stiffness_N_m * overlap - cn * vn;
  out.force_i = -fn * n;
  out.dissipative_force_i = (cn * vn) * n;
  out.power_W = cn * vn * vn;
  out.energy_J = 0.5 * c.stiffness_N_m * overlap * overlap;
  if (c.friction > 0) {
    const Vec3 vt = vrel - vn * n;
    const double vt_norm = norm(vt);
    if (vt_norm > 0) {
      // Regularized Coulomb: viscous below the sliding limit μ|Fn|.
      const double ft = std::min(c.friction * std::abs(fn), cn * vt_norm);
      const Vec3 f_t = (ft / vt_norm) * vt;
      out.force_i += f_t;
      out.dissipative_force_i += f_t;
      out.torque_i = cross(p.radius[i] * n, f_t);
      out.dissipative_torque_i = out.torque_i;
      out.power_W += ft * vt_norm;
    }
  }
  return out;
}

}  // namespace brisance
