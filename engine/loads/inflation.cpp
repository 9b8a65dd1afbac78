#include "engine/loads/inflation.h"

#include <cmath>
#include <string>

#include "engine/common/error.h"

namespace brisance {

Inflation::Inflation(const ParticleStore& p, const InflationSettings& s) : s_(s) {
  if (!(std::isfinite(s.rate_m_per_s3) && s.rate_m_per_s3 >= 0))
    throw InputError("/load/rate_m_per_s3",
                     "load.rate_m_per_s3 = " + std::to_string(s.rate_m_per_s3) +
                         " is out of range; allowed >= 0, finite");
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    if (p.inv_mass[i] == 0) continue;
    particles_.push_back(i);
    mass_kg_.push_back(p.mass(i));
  }
  work_.resize(particles_.size());
}

void Inflation::apply(double t_s, ParticleStore& p) {
  const double a = s_.rate_m_per_s3 * std::max(0.0, t_s - s_.t_start_s);
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    const std::uint32_t i = particles_[k];
    const double dx = p.px[i] - s_.axis_x_m, dy = p.py[i] - s_.axis_y_m;
    const double rho = std::hypot(dx, dy);
    const double s = rho > 0 ? mass_kg_[k] * a / rho : 0.0;
    const Vec3 f{s * dx, s * dy, 0};
    work_.record(k, f, p.position(i));
    p.fx[i] += f.x;
    p.fy[i] += f.y;
  }
}

}  // namespace brisance
