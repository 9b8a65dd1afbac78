#include "engine/loads/planar_constraint.h"

#include <cmath>

#include "engine/kernel/beam_forces.h"

namespace brisance {

void PlanarConstraint::apply(double, ParticleStore& p) {
  double removed_J = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.fz[i] = 0;
    p.tx[i] = 0;
    p.ty[i] = 0;
    if (p.vz[i] != 0 || p.wx[i] != 0 || p.wy[i] != 0) {
      const double m = p.mass(i);
      const double I = p.inv_inertia[i] > 0 ? 1.0 / p.inv_inertia[i] : 0.0;
      removed_J += 0.5 * m * p.vz[i] * p.vz[i] +
                   0.5 * I * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i]);
      p.vz[i] = 0;
      p.wx[i] = 0;
      p.wy[i] = 0;
    }
  }
  work_J_ -= removed_J;
}

double in_plane_p_wave_speed_m_s(const Model& m) {
  double sum = 0, mass = 0;
  for (std::size_t b = 0; b < m.beams.size(); ++b) {
    if (!m.beams.intact[b]) continue;
    const double L = m.beams.rest_length[b];
    const BeamStiffness k = beam_stiffness(m.section, L, m.beams.stiffness_factor[b]);
    const double kn = k.axial, kt = 12 * k.bending / (L * L);
    sum += L * L * (3 * kn / 8 + kt / 8);
  }
  for (std::size_t i = 0; i < m.particles.size(); ++i) mass += m.particles.mass(i);
  return mass > 0 ? std::sqrt(sum / mass) : 0.0;
}

}  // namespace brisance
