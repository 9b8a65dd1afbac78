#include "engine/loads/post_peak_push.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "engine/common/error.h"

namespace brisance {

PostPeakPush::PostPeakPush(const ParticleStore& p, PostPeakScope scope, double P_post_Pa,
                           std::vector<std::uint32_t> particles, std::vector<double> start_s,
                           double duration_s, const BeamStore* beams, double strain_threshold,
                           const PostPeakRegion& region)
    : scope_(scope),
      P_post_Pa_(P_post_Pa),
      particles_(std::move(particles)),
      start_s_(std::move(start_s)),
      duration_s_(duration_s),
      beams_(beams),
      region_(region),
      opening_strain_(2 * strain_threshold) {
  if ((scope == PostPeakScope::bonded_only || scope == PostPeakScope::crack_faces) && !beams)
    throw InputError("/load/post_scope", "post_scope bonded_only and crack_faces need the beams");
  area_m2_.reserve(particles_.size());
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    const std::uint32_t i = particles_[k];
    area_m2_.push_back(M_PI * p.radius[i] * p.radius[i]);
    end_s_ = std::max(end_s_, start_s_[k] + duration_s_);
  }
  if (scope == PostPeakScope::crack_faces) {
    bond_i_ = beams->i;
    bond_j_ = beams->j;
    bond_L0_ = beams->rest_length;
  }
  if (scope != PostPeakScope::all_particles) active_.assign(p.size(), 0);
  if (scope == PostPeakScope::crack_faces) normal_.assign(p.size(), Vec3{});
  work_.resize(particles_.size());
  closed_ = particles_.empty();
}

void PostPeakPush::renumber(const ParticleRenumbering& r, const Model& m) {
  if (scope_ != PostPeakScope::all_particles)
    throw RunError(std::string("load.post_scope ") +
                   (scope_ == PostPeakScope::bonded_only ? "bonded_only" : "crack_faces") +
                   " reads the whole lattice's bonds and cannot be split over ranks; run it on one "
                   "rank, or use all_particles or borehole_wall");
  (void)m;
  const std::vector<std::size_t> kept = r.apply(particles_);
  keep_entries(start_s_, kept);
  keep_entries(area_m2_, kept);
  work_.keep(kept);
}

Vec3 PostPeakPush::radial_unit(const ParticleStore& p, std::uint32_t i) const {
  const double dx = p.px[i] - region_.axis_x_m, dy = p.py[i] - region_.axis_y_m;
  const double rho = std::hypot(dx, dy);
  return rho > 0 ? Vec3{dx / rho, dy / rho, 0} : Vec3{};
}

void PostPeakPush::refresh_bonded(const ParticleStore& p) {
  std::fill(active_.begin(), active_.end(), 0);
  const BeamStore& b = *beams_;
  for (std::size_t k = 0; k < b.size(); ++k)
    if (b.intact[k]) active_[b.i[k]] = active_[b.j[k]] = 1;
  (void)p;
}

void PostPeakPush::refresh_crack_faces(const ParticleStore& p) {
  const std::size_t n = p.size();
  std::fill(active_.begin(), active_.end(), 0);
  std::fill(normal_.begin(), normal_.end(), Vec3{});
  // Faces: particles with an open bond; normals summed in bond order (a fixed order).
  for (std::size_t k = 0; k < bond_i_.size(); ++k) {
    const std::uint32_t i = bond_i_[k], j = bond_j_[k];
    const Vec3 d = p.position(j) - p.position(i);
    const double L = norm(d);
    if (!((L - bond_L0_[k]) > opening_strain_ * bond_L0_[k])) continue;
    const Vec3 u = (1.0 / L) * d;
    normal_[i] -= u;  // i is pushed away from j, j away from i
    normal_[j] += u;
    active_[i] = active_[j] = 1;
  }
  // Crack surfaces: face particles joined by any bond.
  parent_.resize(n);
  std::iota(parent_.begin(), parent_.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  };
  for (std::size_t k = 0; k < bond_i_.size(); ++k) {
    const std::uint32_t i = bond_i_[k], j = bond_j_[k];
    if (!active_[i] || !active_[j]) continue;
    const std::uint32_t a = find(i), c = find(j);
    if (a != c) parent_[std::max(a, c)] = std::min(a, c);
  }
  // Surfaces that reach the hole wall.
  const double reach = region_.hole_radius_m + region_.wall_depth_m;
  std::vector<std::uint8_t> wet(n, 0);
  for (std::uint32_t i = 0; i < n; ++i)
    if (active_[i] && std::hypot(p.px[i] - region_.axis_x_m, p.py[i] - region_.axis_y_m) < reach)
      wet[find(i)] = 1;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!active_[i]) continue;
    const double len = norm(normal_[i]);
    active_[i] = wet[find(i)] && len > 0;
    if (active_[i]) normal_[i] = (1.0 / len) * normal_[i];
  }
}

void PostPeakPush::apply(double t_s, ParticleStore& p) {
  if (closed_) return;
  if (scope_ == PostPeakScope::bonded_only) refresh_bonded(p);
  if (scope_ == PostPeakScope::crack_faces) refresh_crack_faces(p);
  pushed_ = 0;
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    const std::uint32_t i = particles_[k];
    const double t_local = t_s - start_s_[k];
    const bool on = t_local >= 0 && t_local < duration_s_ &&
                    (scope_ == PostPeakScope::all_particles || active_[i]);
    Vec3 f;
    if (on) {
      f = (P_post_Pa_ * area_m2_[k]) *
          (scope_ == PostPeakScope::crack_faces ? normal_[i] : radial_unit(p, i));
      ++pushed_;
    }
    work_.record(k, f, p.position(i));
    p.fx[i] += f.x;
    p.fy[i] += f.y;
    p.fz[i] += f.z;
  }
  // One more record of zero force after the last window closes completes the trapezoid.
  if (t_s > end_s_) closed_ = true;
}

}  // namespace brisance
