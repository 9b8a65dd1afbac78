#include "engine/kernel/beam_forces.h"

#include <cmath>

#include "engine/kernel/parallel.h"

namespace brisance {

void BeamResults::resize(std::size_t n) {
  for (auto* v : {&fx, &fy, &fz, &tix, &tiy, &tiz, &tjx, &tjy, &tjz}) v->assign(n, 0.0);
}

BeamPassStats compute_beam_pass(Model& m, BeamResults& out, bool allow_fracture,
                                double contact_stiffness_N_m) {
  BeamStore& b = m.beams;
  const ParticleStore& p = m.particles;
  const std::size_t n = b.size();
  if (out.fx.size() != n) out.resize(n);
  const double eps_crit = m.material.strain_threshold;
  const double kb = m.material.bending_factor;
  const double EA = m.section.E_Pa * m.section.area(), EI = m.section.E_Pa * m.section.I(),
               GIc = m.section.G_Pa * m.section.Ic();
  return blocked_reduce<BeamPassStats>(n, [&](std::size_t b0, std::size_t b1) {
    BeamPassStats s;
    for (std::size_t k = b0; k < b1; ++k) {
      BeamLoads l{};
      if (b.intact[k]) {
        const BeamDeformation d = beam_deformation(p, b, k);
        const double L0 = b.rest_length[k];
        const double f = b.stiffness_factor[k] / L0;
        const BeamStiffness stiff{f * EA, f * EI, f * GIc};
        if (allow_fracture && breaks(d, L0, kb, eps_crit)) {
          b.intact[k] = 0;
          ++s.newly_broken;
          s.broken_energy_J += beam_energy_J(d, L0, stiff);
          const double overlap = p.radius[b.i[k]] + p.radius[b.j[k]] - d.length;
          if (overlap > 0) s.contact_onset_J += 0.5 * contact_stiffness_N_m * overlap * overlap;
        } else {
          l = beam_loads(d, L0, stiff);
        }
      }
      out.fx[k] = l.force_i.x; out.fy[k] = l.force_i.y; out.fz[k] = l.force_i.z;
      out.tix[k] = l.torque_i.x; out.tiy[k] = l.torque_i.y; out.tiz[k] = l.torque_i.z;
      out.tjx[k] = l.torque_j.x; out.tjy[k] = l.torque_j.y; out.tjz[k] = l.torque_j.z;
    }
    return s;
  });
}

double beam_elastic_energy(const Model& m) {
  const BeamStore& b = m.beams;
  return blocked_sum(b.size(), [&](std::size_t b0, std::size_t b1) {
    double e = 0;
    for (std::size_t k = b0; k < b1; ++k) {
      if (!b.intact[k]) continue;
      const double L0 = b.rest_length[k];
      e += beam_energy_J(beam_deformation(m.particles, b, k), L0,
                         beam_stiffness(m.section, L0, b.stiffness_factor[k]));
    }
    return e;
  });
}

void gather_beam_loads(Model& m, const Adjacency& adj, const BeamResults& r) {
  ParticleStore& p = m.particles;
  const BeamStore& b = m.beams;
  for_blocks(p.size(), [&](std::size_t p0, std::size_t p1) {
    for (std::size_t q = p0; q < p1; ++q) {
      double fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0;
      bool lost = false;
      for (std::uint32_t a = adj.offset[q]; a < adj.offset[q + 1]; ++a) {
        const std::uint32_t k = adj.beam[a];
        lost |= !b.intact[k];
        if (adj.is_i_end[a]) {
          fx += r.fx[k]; fy += r.fy[k]; fz += r.fz[k];
          tx += r.tix[k]; ty += r.tiy[k]; tz += r.tiz[k];
        } else {
          fx -= r.fx[k]; fy -= r.fy[k]; fz -= r.fz[k];
          tx += r.tjx[k]; ty += r.tjy[k]; tz += r.tjz[k];
        }
      }
      p.fx[q] = fx; p.fy[q] = fy; p.fz[q] = fz;
      p.tx[q] = tx; p.ty[q] = ty; p.tz[q] = tz;
      if (lost) p.tag[q] |= tag::lost_beam;
    }
  });
}

namespace {
/// K·r of one beam around its rest state (identity orientations, chord along a0).
void linear_beam(const Vec3& e0, double L0, const BeamStiffness& k, const double* ri,
                 const double* rj, Vec3& fi, Vec3& ti, Vec3& tj) {
  const Vec3 u{rj[0] - ri[0], rj[1] - ri[1], rj[2] - ri[2]};
  const Vec3 thi{ri[3], ri[4], ri[5]}, thj{rj[3], rj[4], rj[5]};
  const Vec3 psi = (1.0 / L0) * cross(e0, u);  // chord rotation
  const Vec3 bi = thi - dot(thi, e0) * e0 - psi;
  const Vec3 bj = thj - dot(thj, e0) * e0 - psi;
  const double phi = dot(e0, thj - thi);
  const Vec3 Mi = k.bending * (4.0 * bi + 2.0 * bj);
  const Vec3 Mj = k.bending * (2.0 * bi + 4.0 * bj);
  // Restoring loads are −K r; with the sign conventions of beam_loads.
  fi = (k.axial * dot(e0, u)) * e0 - (1.0 / L0) * cross(Mi + Mj, e0);
  ti = (k.torsion * phi) * e0 - Mi;
  tj = -(k.torsion * phi) * e0 - Mj;
}
}  // namespace

void apply_linear_stiffness(const Model& m, const Adjacency& adj, const std::vector<double>& x,
                            std::vector<double>& y) {
  const BeamStore& b = m.beams;
  const std::size_t np = m.particles.size();
  y.assign(6 * np, 0.0);
  // Per particle, recompute each adjacent beam: no scatter, so no race and a fixed order.
  for_blocks(np, [&](std::size_t p0, std::size_t p1) {
    for (std::size_t q = p0; q < p1; ++q) {
      double* yq = &y[6 * q];
      for (std::uint32_t a = adj.offset[q]; a < adj.offset[q + 1]; ++a) {
        const std::uint32_t k = adj.beam[a];
        if (!b.intact[k]) continue;
        const double L0 = b.rest_length[k];
        Vec3 fi, ti, tj;
        linear_beam({b.ax[k], b.ay[k], b.az[k]}, L0,
                    beam_stiffness(m.section, L0, b.stiffness_factor[k]), &x[6 * b.i[k]],
                    &x[6 * b.j[k]], fi, ti, tj);
        // y = K x is minus the restoring load.
        if (adj.is_i_end[a]) {
          yq[0] -= fi.x; yq[1] -= fi.y; yq[2] -= fi.z;
          yq[3] -= ti.x; yq[4] -= ti.y; yq[5] -= ti.z;
        } else {
          yq[0] += fi.x; yq[1] += fi.y; yq[2] += fi.z;
          yq[3] -= tj.x; yq[4] -= tj.y; yq[5] -= tj.z;
        }
      }
    }
  });
}

}  // namespace brisance
