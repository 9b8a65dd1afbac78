#include "engine/api/grinding_analysis.h"

#include <algorithm>
#include <cmath>

namespace brisance {

nlohmann::json BodySpin::to_json() const {
  return {{"mean_angular_velocity_rad_s", body_rad_s},
          {"upper_half_angular_velocity_rad_s", upper_rad_s},
          {"lower_half_angular_velocity_rad_s", lower_rad_s},
          {"rim_speed_m_s", rim_speed_m_s},
          {"spin_ratio", spin_ratio}};
}

BodySpin body_spin(const ParticleStore& p, double ax, double ay, double z_mid_m) {
  // [0] body, [1] upper half, [2] lower half.
  double L[3] = {0, 0, 0}, I[3] = {0, 0, 0};
  double rho_max = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.inv_mass[i] > 0)) continue;
    const double m = 1.0 / p.inv_mass[i];
    const double inertia = p.inv_inertia[i] > 0 ? 1.0 / p.inv_inertia[i] : 0.0;
    const double x = p.px[i] - ax, y = p.py[i] - ay;
    const double l = m * (x * p.vy[i] - y * p.vx[i]) + inertia * p.wz[i];
    const double j = m * (x * x + y * y) + inertia;
    rho_max = std::max(rho_max, std::hypot(x, y));
    const int half = p.pz[i] > z_mid_m ? 1 : 2;
    L[0] += l;
    I[0] += j;
    L[half] += l;
    I[half] += j;
  }
  BodySpin s;
  s.body_rad_s = I[0] > 0 ? L[0] / I[0] : 0.0;
  s.upper_rad_s = I[1] > 0 ? L[1] / I[1] : 0.0;
  s.lower_rad_s = I[2] > 0 ? L[2] / I[2] : 0.0;
  s.rim_speed_m_s = std::abs(s.body_rad_s) * rho_max;
  const double halves = 0.5 * (std::abs(s.upper_rad_s) + std::abs(s.lower_rad_s));
  s.spin_ratio = halves > 0 ? std::abs(s.body_rad_s) / halves : 0.0;
  return s;
}

double z_extent_mid_m(const ParticleStore& p) {
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo = std::min(lo, p.pz[i] - p.radius[i]);
    hi = std::max(hi, p.pz[i] + p.radius[i]);
  }
  return p.size() ? 0.5 * (lo + hi) : 0.0;
}

}  // namespace brisance
