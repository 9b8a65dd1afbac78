#include "engine/kernel/bond_damping.h"

#include <algorithm>

#include "engine/kernel/owner_blocks.h"

namespace brisance {

void BondDampingSums::resize(std::size_t n) {
  for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz}) v->assign(n, 0.0);
}

void apply_bond_damping(const Model& m, const Adjacency& adj, const std::vector<double>& x,
                        std::vector<double>& y) {
  const BeamStore& b = m.beams;
  const ParticleStore& p = m.particles;
  const double gamma = m.material.bond_damping_per_s;
  const std::size_t np = p.size();
  y.resize(6 * np);
  // Loads of beam k for the velocities in x, at the rest chord (identity orientations).
  auto loads = [&](std::uint32_t k) {
    const std::uint32_t i = b.i[k], j = b.j[k];
    const double* xi = &x[6 * i];
    const double* xj = &x[6 * j];
    const double L0 = b.rest_length[k];
    return bond_damping_loads(L0 * Vec3{b.ax[k], b.ay[k], b.az[k]},
                              {xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]},
                              {xi[3], xi[4], xi[5]}, {xj[3], xj[4], xj[5]},
                              bond_damping_coefficient(gamma, p.inv_mass[i], p.inv_mass[j]),
                              bond_damping_coefficient(gamma, p.inv_inertia[i], p.inv_inertia[j]));
  };
  // y = C x is minus the damping load.
  auto sub = [](double* yq, const Vec3& f, const Vec3& t) {
    yq[0] -= f.x; yq[1] -= f.y; yq[2] -= f.z;
    yq[3] -= t.x; yq[4] -= t.y; yq[5] -= t.z;
  };
  auto own = [&](std::size_t p0, std::size_t p1) {
    std::fill(y.begin() + 6 * p0, y.begin() + 6 * p1, 0.0);
    for (std::size_t q = p0; q < p1; ++q)
      for (std::uint32_t a = adj.first[q]; a < adj.first[q + 1]; ++a) {
        const std::uint32_t k = adj.owned_beam(a), j = b.j[k];
        if (!b.intact[k]) continue;
        const BondDampingLoads l = loads(k);
        sub(&y[6 * q], l.force_i, l.torque_i);
        if (j >= p0 && j < p1) sub(&y[6 * j], -l.force_i, l.torque_j);
      }
    return 0.0;
  };
  auto incoming = [&](std::size_t, std::size_t, std::uint32_t x0, std::uint32_t x1) {
    for (std::uint32_t a = x0; a < x1; ++a) {
      const std::uint32_t k = adj.incoming[a];
      if (!b.intact[k]) continue;
      const BondDampingLoads l = loads(k);
      sub(&y[6 * b.j[k]], -l.force_i, l.torque_j);
    }
  };
  owner_pass<double>(adj, 0, np, own, incoming);
}

}  // namespace brisance
