#include "engine/loads/quiet_boundary.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/common/error.h"
#include "engine/loads/load_checks.h"
#include "engine/kernel/beam_forces.h"

namespace brisance {

using load_checks::num;
namespace {
void check(const QuietImpedance& z) {
  if (!(z.bulk_density_kg_m3 > 0 && std::isfinite(z.bulk_density_kg_m3)))
    throw InputError(
        "/load/quiet/bulk_density_kg_m3",
        "quiet boundary: bulk density = " + num(z.bulk_density_kg_m3) + " kg/m³; allowed > 0");
  if (!(z.p_wave_speed_m_s > 0 && std::isfinite(z.p_wave_speed_m_s)))
    throw InputError(
        "/load/quiet/p_wave_speed_m_s",
        "quiet boundary: P-wave speed = " + num(z.p_wave_speed_m_s) + " m/s; allowed > 0");
  if (!(z.shear_to_p_ratio >= 0 && z.shear_to_p_ratio <= 1))
    throw InputError("/load/quiet/shear_to_p_ratio",
                     "quiet boundary: c_s/c_p = " + num(z.shear_to_p_ratio) + "; allowed 0..1");
}
}  // namespace

QuietBoundary QuietBoundary::mantle(const ParticleStore& p, const QuietMantleSettings& s) {
  check(s.impedance);
  if (!(s.outer_radius_m > 0))
    throw InputError("/load/quiet/outer_radius_m",
                     "quiet boundary: outer radius = " + num(s.outer_radius_m) + " m; allowed > 0");
  if (!(s.thickness_m >= 0))
    throw InputError(
        "/load/quiet/thickness_m",
        "quiet boundary: thickness = " + num(s.thickness_m) + " m; allowed >= 0 (0: one diameter)");
  QuietBoundary q;
  q.radial_ = true;
  q.axis_x_m_ = s.axis_x_m;
  q.axis_y_m_ = s.axis_y_m;
  double rmax = 0, zlo = 1e300, zhi = -1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    rmax = std::max(rmax, p.radius[i]);
    zlo = std::min(zlo, p.pz[i] - p.radius[i]);
    zhi = std::max(zhi, p.pz[i] + p.radius[i]);
  }
  const double thickness = s.thickness_m > 0 ? s.thickness_m : 2 * rmax;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    const bool in = s.use_quiet_tag
                        ? (p.tag[i] & tag::quiet) != 0
                        : std::hypot(p.px[i] - s.axis_x_m, p.py[i] - s.axis_y_m) + p.radius[i] >
                              s.outer_radius_m - thickness;
    if (in) q.particles_.push_back(i);
  }
  if (q.particles_.empty())
    throw InputError("/load/quiet",
                     "quiet boundary: no particle in the mantle layer (outer radius " +
                         num(s.outer_radius_m) + " m, thickness " + num(thickness) + " m)");
  const double length = std::isnan(s.length_m) ? zhi - zlo : s.length_m;
  const double area = 2 * M_PI * s.outer_radius_m * length / q.particles_.size();
  q.eta_n_ = s.impedance.bulk_density_kg_m3 * s.impedance.p_wave_speed_m_s * area;
  q.eta_t_ = s.impedance.shear_to_p_ratio * q.eta_n_;
  q.work_.resize(q.particles_.size());
  return q;
}

QuietBoundary QuietBoundary::plane(const SurfaceFace& face, const QuietImpedance& z) {
  check(z);
  if (face.particles.empty() || !(face.area_m2 > 0))
    throw InputError("/load/quiet", "quiet boundary: the face needs particles and an area > 0");
  QuietBoundary q;
  q.normal_ = (1.0 / norm(face.outward_normal)) * face.outward_normal;
  q.particles_ = face.particles;
  const double area = face.area_m2 / face.particles.size();
  q.eta_n_ = z.bulk_density_kg_m3 * z.p_wave_speed_m_s * area;
  q.eta_t_ = z.shear_to_p_ratio * q.eta_n_;
  q.work_.resize(q.particles_.size());
  return q;
}

void QuietBoundary::apply(double, ParticleStore& p) {
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    const std::uint32_t i = particles_[k];
    Vec3 n = normal_;
    if (radial_) {
      const double dx = p.px[i] - axis_x_m_, dy = p.py[i] - axis_y_m_;
      const double rho = std::hypot(dx, dy);
      n = rho > 0 ? Vec3{dx / rho, dy / rho, 0} : Vec3{};
    }
    const Vec3 v = p.velocity(i);
    const double vn = dot(v, n);
    const Vec3 f = (-eta_n_ * vn) * n - eta_t_ * (v - vn * n);
    work_.record(k, f, p.position(i));
    p.fx[i] += f.x;
    p.fy[i] += f.y;
    p.fz[i] += f.z;
  }
}

double lattice_p_wave_speed_m_s(const Model& m) {
  return affine_p_wave_speed_m_s(m, [](double kn, double kt) { return kn / 5 + 2 * kt / 15; });
}

double affine_p_wave_speed_m_s(const Model& m, double (*weigh)(double kn, double kt)) {
  double sum = 0, mass = 0;
  for (std::size_t b = 0; b < m.beams.size(); ++b) {
    if (!m.beams.intact[b]) continue;
    const double L = m.beams.rest_length[b];
    const BeamStiffness k = beam_stiffness(m.section, L, m.beams.stiffness_factor[b]);
    sum += L * L * weigh(k.axial, 12 * k.bending / (L * L));
  }
  for (std::size_t i = 0; i < m.particles.size(); ++i) mass += m.particles.mass(i);
  return mass > 0 ? std::sqrt(sum / mass) : 0.0;
}

}  // namespace brisance
