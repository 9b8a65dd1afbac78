#include "engine/kernel/contacts.h"

#include <algorithm>
#include <cmath>

#include "engine/kernel/parallel.h"

namespace brisance {

double ContactParameters::damping_ratio_for_restitution(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return -l / std::sqrt(M_PI * M_PI + l * l);
}

ContactParameters ContactParameters::from(const Material& m, double d_min_m) {
  return {m.contact_stiffness_factor * m.E_Pa * d_min_m,
          damping_ratio_for_restitution(m.restitution), m.friction};
}

static std::size_t count_candidates(const ParticleStore& p) {
  std::size_t n = 0;
  for (std::uint32_t t : p.tag) n += (t & tag::contact_candidate) != 0;
  return n;
}

bool Contacts::needs_rebuild(const ParticleStore& p, bool beams_broke) const {
  if (tagged_at_build_ == SIZE_MAX) return true;
  if (beams_broke && count_candidates(p) != tagged_at_build_) return true;
  const double lim2 = 0.25 * skin_m_ * skin_m_;
  for (std::size_t m = 0; m < members_.size(); ++m) {
    const std::uint32_t i = members_[m];
    const double dx = p.px[i] - ref_x_[m], dy = p.py[i] - ref_y_[m], dz = p.pz[i] - ref_z_[m];
    if (dx * dx + dy * dy + dz * dz > lim2) return true;
  }
  return false;
}

void Contacts::rebuild(const ParticleStore& p) {
  ++rebuilds_;
  members_.clear();
  for (std::uint32_t i = 0; i < p.size(); ++i)
    if (p.tag[i] & tag::contact_candidate) members_.push_back(i);
  tagged_at_build_ = members_.size();
  ref_x_.resize(members_.size());
  ref_y_.resize(members_.size());
  ref_z_.resize(members_.size());
  double r_max = 0;
  for (std::size_t m = 0; m < members_.size(); ++m) {
    const std::uint32_t i = members_[m];
    ref_x_[m] = p.px[i]; ref_y_[m] = p.py[i]; ref_z_[m] = p.pz[i];
    r_max = std::max(r_max, p.radius[i]);
  }
  cells_.build(p, members_, 2 * r_max + skin_m_);
  // Neighbour list in CSR: count, scan, fill — each member's neighbours in cell order.
  std::vector<std::uint32_t> count(members_.size() + 1, 0);
  auto visit = [&](std::size_t m, auto&& emit) {
    const std::uint32_t i = members_[m];
    cells_.for_each_near(p.px[i], p.py[i], p.pz[i], [&](std::uint32_t j) {
      if (j == i) return;
      const double dx = p.px[j] - p.px[i], dy = p.py[j] - p.py[i], dz = p.pz[j] - p.pz[i];
      const double cut = p.radius[i] + p.radius[j] + skin_m_;
      if (dx * dx + dy * dy + dz * dz < cut * cut) emit(j);
    });
  };
  for_blocks(members_.size(), [&](std::size_t m0, std::size_t m1) {
    for (std::size_t m = m0; m < m1; ++m) visit(m, [&](std::uint32_t) { ++count[m + 1]; });
  });
  for (std::size_t m = 0; m < members_.size(); ++m) count[m + 1] += count[m];
  nbr_offset_ = count;
  nbr_.resize(nbr_offset_.back());
  for_blocks(members_.size(), [&](std::size_t m0, std::size_t m1) {
    for (std::size_t m = m0; m < m1; ++m) {
      std::uint32_t w = nbr_offset_[m];
      visit(m, [&](std::uint32_t j) { nbr_[w++] = j; });
    }
  });
}

bool Contacts::bonded(const Model& m, const Adjacency& adj, std::uint32_t i, std::uint32_t j) {
  return adj.bonded(m.beams, i, j);
}

namespace {
struct PairLoad {
  Vec3 force_i, torque_i;
  double power_W = 0, energy_J = 0;
  bool touching = false;
};

PairLoad pair_load(const ParticleStore& p, const ContactParameters& c, std::uint32_t i,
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
      out.torque_i = cross(p.radius[i] * n, f_t);
      out.power_W += ft * vt_norm;
    }
  }
  return out;
}
}  // namespace

ContactStepStats Contacts::add_forces(Model& m, const Adjacency& adj, bool beams_broke) {
  ParticleStore& p = m.particles;
  if (needs_rebuild(p, beams_broke)) rebuild(p);
  ContactStepStats s = blocked_reduce<ContactStepStats>(members_.size(), [&](std::size_t m0,
                                                                             std::size_t m1) {
    ContactStepStats block;
    for (std::size_t mi = m0; mi < m1; ++mi) {
      const std::uint32_t i = members_[mi];
      Vec3 f, t;
      for (std::uint32_t s = nbr_offset_[mi]; s < nbr_offset_[mi + 1]; ++s) {
        const std::uint32_t j = nbr_[s];
        const PairLoad l = pair_load(p, params_, i, j);
        if (!l.touching || bonded(m, adj, i, j)) continue;
        f += l.force_i;
        t += l.torque_i;
        block.dissipated_power_W += l.power_W;
        ++block.active_pairs;
      }
      p.fx[i] += f.x; p.fy[i] += f.y; p.fz[i] += f.z;
      p.tx[i] += t.x; p.ty[i] += t.y; p.tz[i] += t.z;
    }
    return block;
  });
  // Each pair was visited from both sides.
  s.dissipated_power_W *= 0.5;
  s.active_pairs /= 2;
  return s;
}

double Contacts::elastic_energy(const Model& m, const Adjacency& adj) const {
  const std::size_t nm = members_.size();
  return 0.5 * blocked_sum(nm, [&](std::size_t m0, std::size_t m1) {
           double e = 0;
           for (std::size_t mi = m0; mi < m1; ++mi) {
             const std::uint32_t i = members_[mi];
             for (std::uint32_t s = nbr_offset_[mi]; s < nbr_offset_[mi + 1]; ++s) {
               const PairLoad l = pair_load(m.particles, params_, i, nbr_[s]);
               if (l.touching && !bonded(m, adj, i, nbr_[s])) e += l.energy_J;
             }
           }
           return e;
         });
}

}  // namespace brisance
