#include "engine/loads/planar_constraint.h"

#include <algorithm>

#include "engine/kernel/parallel.h"

#include <cmath>

#include "engine/loads/quiet_boundary.h"

namespace brisance {

void PlanarConstraint::apply(double, ParticleStore& p) {
  double removed_J = 0;
  const std::size_t end = std::min(end_, p.size());
  for (std::size_t i = begin_; i < end; ++i) {
    if (i > begin_ && i % kBlock == 0) {
      work_.add(-removed_J);
      removed_J = 0;
    }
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
  work_.add(-removed_J);
}

double in_plane_p_wave_speed_m_s(const Model& m) {
  return affine_p_wave_speed_m_s(m, [](double kn, double kt) { return 3 * kn / 8 + kt / 8; });
}

}  // namespace brisance
