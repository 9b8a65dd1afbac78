#pragma once
// Hand-built particle sets for the load tests.
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/model/model.h"

namespace brisance::test {

/// Rings of n_theta particles of diameter d at radius ring_radius around the z axis, n_z layers
/// with centres at z = d/2 + k d. Returns the indices of the new particles.
inline std::vector<std::uint32_t> add_rings(ParticleStore& p, double ring_radius_m, int n_theta,
                                            int n_z, double d_m, double density = 2400) {
  std::vector<std::uint32_t> ids;
  for (int k = 0; k < n_z; ++k)
    for (int j = 0; j < n_theta; ++j) {
      const double th = 2 * M_PI * (j + 0.5 * (k % 2)) / n_theta;
      ids.push_back(static_cast<std::uint32_t>(
          p.add({ring_radius_m * std::cos(th), ring_radius_m * std::sin(th), 0.5 * d_m + k * d_m},
                0.5 * d_m, density)));
    }
  return ids;
}

inline void clear_forces(ParticleStore& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    p.fx[i] = p.fy[i] = p.fz[i] = p.tx[i] = p.ty[i] = p.tz[i] = 0;
}

inline double kinetic_energy_J(const ParticleStore& p) {
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += 0.5 * p.mass(i) * dot(p.velocity(i), p.velocity(i));
  return e;
}

/// Free particles (no beams) with a plain kick–drift–kick of the loads' forces, the integrator
/// of the Simulation without beams, contacts or damping.
template <class LoadT>
void integrate_free(ParticleStore& p, LoadT& load, double dt_s, int steps) {
  clear_forces(p);
  load.apply(0.0, p);
  for (int s = 1; s <= steps; ++s) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.vx[i] += 0.5 * dt_s * p.inv_mass[i] * p.fx[i];
      p.vy[i] += 0.5 * dt_s * p.inv_mass[i] * p.fy[i];
      p.vz[i] += 0.5 * dt_s * p.inv_mass[i] * p.fz[i];
      p.px[i] += dt_s * p.vx[i];
      p.py[i] += dt_s * p.vy[i];
      p.pz[i] += dt_s * p.vz[i];
    }
    clear_forces(p);
    load.apply(s * dt_s, p);
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.vx[i] += 0.5 * dt_s * p.inv_mass[i] * p.fx[i];
      p.vy[i] += 0.5 * dt_s * p.inv_mass[i] * p.fy[i];
      p.vz[i] += 0.5 * dt_s * p.inv_mass[i] * p.fz[i];
    }
  }
}

}  // namespace brisance::test
