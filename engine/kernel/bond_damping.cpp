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
  assemble_minus_beam_loads(b, adj, np, y, [&](std::uint32_t k, Vec3& fi, Vec3& ti, Vec3& tj) {
    const BondDampingLoads l = loads(k);
    fi = l.force_i, ti = l.torque_i, tj = l.torque_j;
  });
}

}  // namespace brisance
