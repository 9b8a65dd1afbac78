#include "engine/loads/initial_velocity.h"

namespace brisance {

void set_expansion_velocity(ParticleStore& p, double strain_rate_per_s) {
  const std::size_t n = p.size();
  if (n == 0) return;
  double cx = 0, cy = 0, cz = 0;
  for (std::size_t i = 0; i < n; ++i) { cx += p.px[i]; cy += p.py[i]; cz += p.pz[i]; }
  cx /= n; cy /= n; cz /= n;
  for (std::size_t i = 0; i < n; ++i) {
    if (p.inv_mass[i] == 0) continue;
    p.set_velocity(i, {strain_rate_per_s * (p.px[i] - cx), strain_rate_per_s * (p.py[i] - cy),
                       strain_rate_per_s * (p.pz[i] - cz)});
  }
}

}  // namespace brisance
