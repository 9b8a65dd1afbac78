#include "engine/kernel/beam_forces.h"

#include <algorithm>
#include <cmath>

#include "engine/kernel/beam_chunk.h"
#include "engine/kernel/bond_damping.h"
#include "engine/kernel/owner_blocks.h"
#include "engine/kernel/parallel.h"

namespace brisance {

void BeamResults::resize(std::size_t n) {
  for (auto* v : {&fx, &fy, &fz, &tix, &tiy, &tiz, &tjx, &tjy, &tjz}) v->assign(n, 0.0);
}

namespace {

/// Stiffness constants and fracture parameters shared by all beams of one pass.
struct PassConstants {
  double EA, EI, GIc, eps_crit, kb;
  explicit PassConstants(const Model& m)
      : EA(m.section.E_Pa * m.section.area()),
        EI(m.section.E_Pa * m.section.I()),
        GIc(m.section.G_Pa * m.section.Ic()),
        eps_crit(m.material.strain_threshold),
        kb(m.material.bending_factor) {}
  BeamStiffness stiffness(const BeamStore& b, std::size_t k, double L0) const {
    const double f = b.stiffness_factor[k] / L0;
    return {f * EA, f * EI, f * GIc};
  }
};

/// Marks beam k broken and books what it held: its elastic energy with the half-step power
/// correction (see BeamPassStats::broken_power_W) and the contact energy of an overlapping pair.
/// The one bookkeeping of a break, for both the scalar and the chunked pass.
inline void book_break(Model& m, const BeamStiffness& stiff, const BeamDeformation& d,
                       std::size_t k, double contact_stiffness_N_m, BeamPassStats& s) {
  const ParticleStore& p = m.particles;
  BeamStore& b = m.beams;
  const std::uint32_t i = b.i[k], j = b.j[k];
  const double L0 = b.rest_length[k];
  b.intact[k] = 0;
  ++s.newly_broken;
  s.broken_energy_J += beam_energy_J(d, L0, stiff);
  s.broken_power_W += beam_power_W(p, i, j, beam_loads(d, L0, stiff));
  const double overlap = p.radius[i] + p.radius[j] - d.length;
  if (overlap > 0) s.contact_onset_J += 0.5 * contact_stiffness_N_m * overlap * overlap;
}

/// Adds beam k's bond damping loads to its elastic loads `l` (the chunked pass's order).
inline void add_bond_damping(const ParticleStore& p, const BeamStore& b, std::size_t k,
                             double gamma_per_s, BeamLoads& l) {
  const std::uint32_t i = b.i[k], j = b.j[k];
  const BondDampingLoads dl = bond_damping_loads(
      Vec3{p.px[j] - p.px[i], p.py[j] - p.py[i], p.pz[j] - p.pz[i]},
      Vec3{p.vx[j] - p.vx[i], p.vy[j] - p.vy[i], p.vz[j] - p.vz[i]}, p.angular_velocity(i),
      p.angular_velocity(j), bond_damping_coefficient(gamma_per_s, p.inv_mass[i], p.inv_mass[j]),
      bond_damping_coefficient(gamma_per_s, p.inv_inertia[i], p.inv_inertia[j]));
  l.force_i += dl.force_i;
  l.torque_i += dl.torque_i;
  l.torque_j += dl.torque_j;
}

/// Tests beam k (intact) for fracture; if it breaks, marks it and books its energies.
/// Otherwise returns its loads in `l`. One function for both passes and both phases, so the
/// owner and the incoming side compute bit-identical loads.
inline bool load_or_break(Model& m, const PassConstants& c, std::size_t k, bool allow_fracture,
                          double contact_stiffness_N_m, BeamPassStats& s, BeamLoads& l) {
  const ParticleStore& p = m.particles;
  BeamStore& b = m.beams;
  const BeamDeformation d = beam_deformation(p, b, k);
  const double L0 = b.rest_length[k];
  const BeamStiffness stiff = c.stiffness(b, k, L0);
  if (allow_fracture && breaks(d, L0, c.kb, c.eps_crit)) {
    book_break(m, stiff, d, k, contact_stiffness_N_m, s);
    return false;
  }
  l = beam_loads(d, L0, stiff);
  if (m.material.bond_damping_per_s > 0) add_bond_damping(p, b, k, m.material.bond_damping_per_s, l);
  return true;
}

}  // namespace

namespace {
/// Raw views of the force and torque accumulators, so the scatter loops keep them in registers.
struct Accumulators {
  double *fx, *fy, *fz, *tx, *ty, *tz;
  explicit Accumulators(ParticleStore& p)
      : fx(p.fx.data()), fy(p.fy.data()), fz(p.fz.data()),
        tx(p.tx.data()), ty(p.ty.data()), tz(p.tz.data()) {}
};
}  // namespace

namespace {

/// The chunk of beams `ids` (or k0...) with or without bond damping.
template <bool kDamped>
[[gnu::always_inline]] inline void chunk_loads(const BeamChunkInput& in, const std::uint32_t* ids,
                                               std::size_t k0, int count, BeamChunk& ch,
                                               BeamChunkDamping& dmp) {
  if constexpr (kDamped)
    compute_damped_beam_chunk(in, ids, k0, count, ch, dmp);
  else
    compute_beam_chunk(in, ids, k0, count, ch);
}

/// Raw views of the bond damping sums (empty when undamped).
struct DampingAccumulators {
  double *fx = nullptr, *fy = nullptr, *fz = nullptr, *tx = nullptr, *ty = nullptr, *tz = nullptr;
  explicit DampingAccumulators(BondDampingSums* s) {
    if (!s) return;
    fx = s->fx.data(); fy = s->fy.data(); fz = s->fz.data();
    tx = s->tx.data(); ty = s->ty.data(); tz = s->tz.data();
  }
};

template <bool kDamped>
BeamPassTotals beam_pass_impl(Model& m, const Adjacency& adj, bool allow_fracture,
                             double contact_stiffness_N_m, BondDampingSums* damping,
                             BeamPassScratch& scratch, bool sum_energy) {
  ParticleStore& p = m.particles;
  BeamStore& b = m.beams;
  const PassConstants c(m);
  // Phase 2 tests fracture too: for a beam owned in this process phase 1 already decided (an
  // intact beam that held there holds again, same inputs and arithmetic); a beam owned by a
  // ghost is decided here, as its own rank decides it.
  const BeamChunkInput owner_in(m, allow_fracture), incoming_in(m, allow_fracture);
  std::uint8_t* const intact_of = b.intact.data();
  const std::uint32_t* order = adj.order.empty() ? nullptr : adj.order.data();
  const std::uint32_t* bi = b.i.data();
  const std::uint32_t* bj = b.j.data();
  std::uint32_t* tags = p.tag.data();
  const Accumulators acc(p);
  const DampingAccumulators dacc(damping);
  // Undamped, the owner hands each crossing beam's loads to phase 2 (CrossingLoads); damped
  // passes compute crossing beams again on the j side.
  constexpr bool kHandOver = !kDamped;
  const std::size_t block = adj.block_particles;
  if (kHandOver && scratch.crossing.size() != adj.incoming.size())
    scratch.crossing.resize(adj.incoming.size());
  CrossingLoads* const handed = scratch.crossing.data();
  const std::uint32_t* const crossing_slot = adj.crossing_slot.data();
  // Phase 1: the block's own beams, chunk by chunk in owner order; loads go to i, and to j
  // when j is in the block. Fracture is decided here, once per beam.
  auto own = [&](std::size_t p0, std::size_t p1) {
    BeamPassStats s;
    // Locals, not captures: the loop's byte stores (tags, intact flags) may alias anything
    // reached through a reference, which would reload every pointer for every beam.
    const Accumulators a = acc;
    const DampingAccumulators da = dacc;
    const std::uint32_t* const ord = order;
    const std::uint32_t* const i_of = bi;
    const std::uint32_t* const j_of = bj;
    std::uint32_t* const tg = tags;
    // The block's sums are kept particle by particle (force and torque side by side), so a j
    // end's six additions touch one cache line instead of six arrays' lines; copied to the
    // store's arrays at the end of the block (same additions in the same order).
    thread_local std::vector<double> block_loads;
    const std::size_t span = p1 - p0;
    if (block_loads.size() < 6 * span) block_loads.resize(6 * span);
    double* const sum = block_loads.data();
    std::fill(sum, sum + 6 * span, 0.0);
    if constexpr (kDamped) {
      for (double* v : {da.fx, da.fy, da.fz, da.tx, da.ty, da.tz}) std::fill(v + p0, v + p1, 0.0);
    }
    BeamChunk ch;
    BeamChunkDamping dm;
    double energy_J[kBeamChunk];
    BeamChunk energy_ch;  // damped passes' energy lanes only
    // The owner order groups beams by i: i's loads are summed in registers over its run of
    // beams and added once. j's are added to memory directly.
    std::uint32_t run_i = static_cast<std::uint32_t>(p0);
    double sfx = 0, sfy = 0, sfz = 0, stx = 0, sty = 0, stz = 0;
    double dfx = 0, dfy = 0, dfz = 0, dtx = 0, dty = 0, dtz = 0;
    auto flush = [&]() {
      double* const q = sum + 6 * (run_i - p0);
      q[0] += sfx; q[1] += sfy; q[2] += sfz;
      q[3] += stx; q[4] += sty; q[5] += stz;
      sfx = sfy = sfz = stx = sty = stz = 0;
      if constexpr (kDamped) {
        da.fx[run_i] += dfx; da.fy[run_i] += dfy; da.fz[run_i] += dfz;
        da.tx[run_i] += dtx; da.ty[run_i] += dty; da.tz[run_i] += dtz;
        dfx = dfy = dfz = dtx = dty = dtz = 0;
      }
    };
    std::uint32_t next_crossing = adj.crossing_offset[p0 / block];
    CrossingLoads* const hand = handed;
    const std::uint32_t* const slot = crossing_slot;
    const std::uint32_t a_end = adj.first[p1];
    for (std::uint32_t a0 = adj.first[p0]; a0 < a_end; a0 += kBeamChunk) {
      const int count = static_cast<int>(std::min<std::uint32_t>(kBeamChunk, a_end - a0));
      // The energies are summed below in owner order over the beams that hold, as
      // owned_beam_elastic_energy sums them; undamped, from the loads' own deformations
      // (damped, the undamped lanes are computed once more for them, in a chunk of their own).
      const std::uint32_t* const ids = ord ? ord + a0 : nullptr;
      if (!kDamped && sum_energy) {
        compute_beam_chunk_with_energy(owner_in, ids, a0, count, ch, energy_J);
      } else {
        chunk_loads<kDamped>(owner_in, ids, a0, count, ch, dm);
        if (sum_energy) compute_beam_chunk_with_energy(owner_in, ids, a0, count, energy_ch, energy_J);
      }
      for (int l = 0; l < count; ++l) {
        const std::uint32_t k = ord ? ord[a0 + l] : a0 + l;
        const std::uint32_t i = i_of[k], j = j_of[k];
        if (i != run_i) {
          flush();
          run_i = i;
        }
        const bool local = std::size_t{j} - p0 < span;  // p0 ≤ j < p1
        if constexpr (kHandOver) {
          if (std::size_t{j} - p0 >= block)  // j in another block (p0 starts a block)
            hand[slot[next_crossing++]] = {ch.fx[l],  ch.fy[l],  ch.fz[l],    ch.tjx[l],
                                           ch.tjy[l], ch.tjz[l], ch.state[l], j};
        }
        if (ch.state[l] != kLaneLoaded) {
          if (ch.state[l] == kLaneBreaksNow)
            book_break(m, c.stiffness(b, k, b.rest_length[k]), beam_deformation(p, b, k), k,
                       contact_stiffness_N_m, s);
          tg[i] |= tag::lost_beam;
          if (local) tg[j] |= tag::lost_beam;
          continue;
        }
        if (sum_energy) s.elastic_energy_J += energy_J[l];
        sfx += ch.fx[l]; sfy += ch.fy[l]; sfz += ch.fz[l];
        stx += ch.tix[l]; sty += ch.tiy[l]; stz += ch.tiz[l];
        if constexpr (kDamped) {
          dfx += dm.fx[l]; dfy += dm.fy[l]; dfz += dm.fz[l];
          dtx += dm.tix[l]; dty += dm.tiy[l]; dtz += dm.tiz[l];
        }
        if (local) {
          double* const q = sum + 6 * (j - p0);
          q[0] -= ch.fx[l]; q[1] -= ch.fy[l]; q[2] -= ch.fz[l];
          q[3] += ch.tjx[l]; q[4] += ch.tjy[l]; q[5] += ch.tjz[l];
          if constexpr (kDamped) {
            da.fx[j] -= dm.fx[l]; da.fy[j] -= dm.fy[l]; da.fz[j] -= dm.fz[l];
            da.tx[j] += dm.tjx[l]; da.ty[j] += dm.tjy[l]; da.tz[j] += dm.tjz[l];
          }
        }
      }
    }
    flush();
    for (std::size_t q = 0; q < span; ++q) {
      const double* const r = sum + 6 * q;
      a.fx[p0 + q] = r[0]; a.fy[p0 + q] = r[1]; a.fz[p0 + q] = r[2];
      a.tx[p0 + q] = r[3]; a.ty[p0 + q] = r[4]; a.tz[p0 + q] = r[5];
    }
    return s;
  };
  // Phase 2: beams whose j end is in this block and whose owner is not, computed again for j.
  auto incoming = [&](std::size_t, std::size_t, std::uint32_t x0, std::uint32_t x1) {
    const Accumulators a = acc;
    const DampingAccumulators da = dacc;
    const std::uint32_t* const in_ids = adj.incoming.data();
    const std::uint32_t* const j_of = bj;
    std::uint32_t* const tg = tags;
    const std::uint32_t* const i_of = bi;
    const std::size_t own0 = m.owned_begin(), owned = m.owned_end() - m.owned_begin();
    const bool owns_all = own0 == 0 && owned == p.size();  // one process: no ghost owners
    BeamChunk ch;
    BeamChunkDamping dm;
    for (std::uint32_t a0 = x0; a0 < x1; a0 += kBeamChunk) {
      const int count = static_cast<int>(std::min<std::uint32_t>(kBeamChunk, x1 - a0));
      if constexpr (kHandOver) {
        // Owners all here: phase 1 handed over their numbers (the ones a second evaluation
        // would give), applied in the same order.
        bool all_owned = true;
        if (!owns_all)
          for (int l = 0; l < count; ++l)
            all_owned &= std::size_t{i_of[in_ids[a0 + l]]} - own0 < owned;
        if (all_owned) {
          for (int l = 0; l < count; ++l) {
            const CrossingLoads& h = handed[a0 + l];
            const std::uint32_t j = h.j;
            if (h.state != kLaneLoaded) {
              tg[j] |= tag::lost_beam;
              continue;
            }
            a.fx[j] -= h.fx; a.fy[j] -= h.fy; a.fz[j] -= h.fz;
            a.tx[j] += h.tx; a.ty[j] += h.ty; a.tz[j] += h.tz;
          }
          continue;
        }
      }
      chunk_loads<kDamped>(incoming_in, in_ids + a0, 0, count, ch, dm);
      for (int l = 0; l < count; ++l) {
        const std::uint32_t j = j_of[in_ids[a0 + l]];
        if (ch.state[l] != kLaneLoaded) {
          if (ch.state[l] == kLaneBreaksNow) intact_of[in_ids[a0 + l]] = 0;  // ghost-owned beam
          tg[j] |= tag::lost_beam;
          continue;
        }
        a.fx[j] -= ch.fx[l]; a.fy[j] -= ch.fy[l]; a.fz[j] -= ch.fz[l];
        a.tx[j] += ch.tjx[l]; a.ty[j] += ch.tjy[l]; a.tz[j] += ch.tjz[l];
        if constexpr (kDamped) {
          da.fx[j] -= dm.fx[l]; da.fy[j] -= dm.fy[l]; da.fz[j] -= dm.fz[l];
          da.tx[j] += dm.tjx[l]; da.ty[j] += dm.tjy[l]; da.tz[j] += dm.tjz[l];
        }
      }
    }
  };
  return owner_pass<BeamPassTotals, BeamPassStats>(adj, m.owned_begin(), m.owned_end(), own,
                                                   incoming);
}

}  // namespace

BeamPassTotals beam_pass(Model& m, const Adjacency& adj, bool allow_fracture,
                         double contact_stiffness_N_m, BondDampingSums* damping,
                         BeamPassScratch* scratch, bool sum_elastic_energy) {
  BeamPassScratch local;
  BeamPassScratch& buffers = scratch ? *scratch : local;
  if (m.material.bond_damping_per_s > 0) {
    BondDampingSums scratch;
    if (!damping) {
      scratch.resize(m.particles.size());
      damping = &scratch;
    } else if (damping->fx.size() != m.particles.size()) {
      damping->resize(m.particles.size());
    }
    return beam_pass_impl<true>(m, adj, allow_fracture, contact_stiffness_N_m, damping, buffers,
                                sum_elastic_energy);
  }
  return beam_pass_impl<false>(m, adj, allow_fracture, contact_stiffness_N_m, nullptr, buffers,
                               sum_elastic_energy);
}

BeamPassStats compute_beam_pass(Model& m, BeamResults& out, bool allow_fracture,
                                double contact_stiffness_N_m) {
  BeamStore& b = m.beams;
  const std::size_t n = b.size();
  if (out.fx.size() != n) out.resize(n);
  const PassConstants c(m);
  return blocked_reduce<BeamPassStats>(n, [&](std::size_t b0, std::size_t b1) {
    BeamPassStats s;
    for (std::size_t k = b0; k < b1; ++k) {
      BeamLoads l{};
      if (b.intact[k] && !load_or_break(m, c, k, allow_fracture, contact_stiffness_N_m, s, l))
        l = BeamLoads{};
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

ExactSum owned_beam_elastic_energy(const Model& m, const Adjacency& adj) {
  const BeamStore& b = m.beams;
  return blocked_reduce_in<ExactSum, double>(
      m.owned_begin(), m.owned_end(),
      [&](std::size_t p0, std::size_t p1) {
        double e = 0;
        for (std::uint32_t a = adj.first[p0]; a < adj.first[p1]; ++a) {
          const std::uint32_t k = adj.owned_beam(a);
          if (!b.intact[k]) continue;
          const double L0 = b.rest_length[k];
          e += beam_energy_J(beam_deformation(m.particles, b, k), L0,
                             beam_stiffness(m.section, L0, b.stiffness_factor[k]));
        }
        return e;
      },
      adj.block_particles);
}

void gather_beam_loads(Model& m, const Adjacency& adj, const BeamResults& r) {
  ParticleStore& p = m.particles;
  const BeamStore& b = m.beams;
  auto own = [&](std::size_t p0, std::size_t p1) {
    for (std::size_t q = p0; q < p1; ++q) {
      p.fx[q] = p.fy[q] = p.fz[q] = 0;
      p.tx[q] = p.ty[q] = p.tz[q] = 0;
    }
    for (std::size_t q = p0; q < p1; ++q) {
      Vec3 f, t;  // q's own beams summed first, then added (the order beam_pass uses)
      for (std::uint32_t a = adj.first[q]; a < adj.first[q + 1]; ++a) {
        const std::uint32_t k = adj.owned_beam(a), j = b.j[k];
        const bool local = j >= p0 && j < p1;
        if (!b.intact[k]) {
          p.tag[q] |= tag::lost_beam;
          if (local) p.tag[j] |= tag::lost_beam;
          continue;
        }
        f += Vec3{r.fx[k], r.fy[k], r.fz[k]};
        t += Vec3{r.tix[k], r.tiy[k], r.tiz[k]};
        if (local) {
          p.fx[j] -= r.fx[k]; p.fy[j] -= r.fy[k]; p.fz[j] -= r.fz[k];
          p.tx[j] += r.tjx[k]; p.ty[j] += r.tjy[k]; p.tz[j] += r.tjz[k];
        }
      }
      p.fx[q] += f.x; p.fy[q] += f.y; p.fz[q] += f.z;
      p.tx[q] += t.x; p.ty[q] += t.y; p.tz[q] += t.z;
    }
    return 0.0;
  };
  auto incoming = [&](std::size_t, std::size_t, std::uint32_t x0, std::uint32_t x1) {
    for (std::uint32_t x = x0; x < x1; ++x) {
      const std::uint32_t k = adj.incoming[x], j = b.j[k];
      if (!b.intact[k]) {
        p.tag[j] |= tag::lost_beam;
        continue;
      }
      p.fx[j] -= r.fx[k]; p.fy[j] -= r.fy[k]; p.fz[j] -= r.fz[k];
      p.tx[j] += r.tjx[k]; p.ty[j] += r.tjy[k]; p.tz[j] += r.tjz[k];
    }
  };
  owner_pass<double>(adj, 0, p.size(), own, incoming);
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
  auto loads = [&](std::uint32_t k, Vec3& fi, Vec3& ti, Vec3& tj) {
    const double L0 = b.rest_length[k];
    linear_beam({b.ax[k], b.ay[k], b.az[k]}, L0,
                beam_stiffness(m.section, L0, b.stiffness_factor[k]), &x[6 * b.i[k]],
                &x[6 * b.j[k]], fi, ti, tj);
  };
  // y = K x is minus the restoring load.
  assemble_minus_beam_loads(b, adj, np, y, loads);
}

}  // namespace brisance
