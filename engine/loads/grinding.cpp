#include "engine/loads/grinding.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/common/error.h"

namespace brisance {

Grinding::Grinding(const ParticleStore& p, const GrindingSettings& s) : s_(s) {
  for (const auto& [field, v] : {std::pair{"axial_rate_m_per_s3", s.axial_rate_m_per_s3},
                                 std::pair{"tangential_rate_m_per_s3", s.tangential_rate_m_per_s3}})
    if (!(std::isfinite(v) && v >= 0))
      throw InputError(std::string("/load/") + field, std::string("load.") + field + " = " +
                                                          std::to_string(v) +
                                                          " is out of range; allowed >= 0, finite");
  double zlo = 1e300, zhi = -1e300;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    zlo = std::min(zlo, p.pz[i] - p.radius[i]);
    zhi = std::max(zhi, p.pz[i] + p.radius[i]);
    if (p.inv_mass[i] == 0) continue;
    particles_.push_back(i);
    mass_kg_.push_back(p.mass(i));
  }
  if (std::isnan(s_.z_mid_m)) s_.z_mid_m = 0.5 * (zlo + zhi);
  z_tol_m_ = p.size() ? 1e-9 * (zhi - zlo) : 0.0;
  if (s_.torsion == GrindingTorsion::opposite_halves) {
    // Torque of the unit tangential acceleration per half: Σ m ρ.
    double above = 0, below = 0;
    for (std::size_t k = 0; k < particles_.size(); ++k) {
      const std::uint32_t i = particles_[k];
      const double dz = p.pz[i] - s_.z_mid_m;
      const double mr = mass_kg_[k] * std::hypot(p.px[i] - s_.axis_x_m, p.py[i] - s_.axis_y_m);
      if (dz > z_tol_m_) above += mr;
      if (dz < -z_tol_m_) below += mr;
    }
    lower_weight_ = below > 0 ? above / below : 0.0;
  }
  work_.resize(particles_.size());
}

void Grinding::apply(double t_s, ParticleStore& p) {
  const double g = std::max(0.0, t_s - s_.t_start_s);
  const double a_axial = s_.axial_rate_m_per_s3 * g, a_tan = s_.tangential_rate_m_per_s3 * g;
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    const std::uint32_t i = particles_[k];
    const double m = mass_kg_[k];
    const double dz = p.pz[i] - s_.z_mid_m;
    const double fz = std::abs(dz) > z_tol_m_ ? (dz > 0 ? -m * a_axial : m * a_axial) : 0.0;
    const double dx = p.px[i] - s_.axis_x_m, dy = p.py[i] - s_.axis_y_m;
    const double rho = std::hypot(dx, dy);
    // Clockwise seen from +z: −θ̂ = (dy, −dx)/ρ; the lower half the other way when opposite.
    double h = 1;
    if (s_.torsion == GrindingTorsion::opposite_halves)
      h = dz > z_tol_m_ ? 1.0 : (dz < -z_tol_m_ ? -lower_weight_ : 0.0);
    const double s = rho > 0 ? h * m * a_tan / rho : 0.0;
    const Vec3 f{s * dy, -s * dx, fz};
    work_.record(k, f, p.position(i));
    p.fx[i] += f.x;
    p.fy[i] += f.y;
    p.fz[i] += f.z;
  }
}

}  // namespace brisance
