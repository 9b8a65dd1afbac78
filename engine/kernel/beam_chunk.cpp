#include "engine/kernel/beam_chunk.h"

#include <cmath>
#include <limits>

#include "engine/kernel/beam_forces.h"
#include "engine/kernel/bond_damping.h"
#include "engine/kernel/lane_sqrt.h"

namespace brisance {

namespace {
struct ChordLanes {
  double dx[kBeamChunk], dy[kBeamChunk], dz[kBeamChunk];
  double root[kBeamChunk];  ///< d·d, then √(d·d)
};

/// Everything one undamped lane reads, gathered from the particle and beam arrays into
/// contiguous lanes first (a plain scalar copy), so the arithmetic loop reads unit-stride
/// arrays only: the compiler's emulated gathers and index bookkeeping inside the vector loop
/// cost more than the arithmetic itself.
struct BeamLanes {
  double dx[kBeamChunk], dy[kBeamChunk], dz[kBeamChunk];
  double root[kBeamChunk];  ///< d·d, then √(d·d)
  double qiw[kBeamChunk], qix[kBeamChunk], qiy[kBeamChunk], qiz[kBeamChunk];
  double qjw[kBeamChunk], qjx[kBeamChunk], qjy[kBeamChunk], qjz[kBeamChunk];
};

/// The beam arrays of a chunk as lanes: the store's own arrays from k0 for a run of
/// consecutive beams, or copies of the beams `ids`.
struct BeamRowLanes {
  const double *ax, *ay, *az, *L0;
  const float* factor;
  const std::uint8_t* intact;
};
struct BeamRowCopies {
  double ax[kBeamChunk], ay[kBeamChunk], az[kBeamChunk], L0[kBeamChunk];
  float factor[kBeamChunk];
  std::uint8_t intact[kBeamChunk];
};
}  // namespace

BeamChunkInput::BeamChunkInput(const Model& m, bool allow)
    : px(m.particles.px.data()),
      py(m.particles.py.data()),
      pz(m.particles.pz.data()),
      qw(m.particles.qw.data()),
      qx(m.particles.qx.data()),
      qy(m.particles.qy.data()),
      qz(m.particles.qz.data()),
      bi(m.beams.i.data()),
      bj(m.beams.j.data()),
      rest_length(m.beams.rest_length.data()),
      ax(m.beams.ax.data()),
      ay(m.beams.ay.data()),
      az(m.beams.az.data()),
      stiffness_factor(m.beams.stiffness_factor.data()),
      intact(m.beams.intact.data()),
      EA(m.section.E_Pa * m.section.area()),
      EI(m.section.E_Pa * m.section.I()),
      GIc(m.section.G_Pa * m.section.Ic()),
      bending_factor(m.material.bending_factor),
      // An infinite threshold never breaks: no flag to branch on in the loop.
      eps_crit(allow ? m.material.strain_threshold : std::numeric_limits<double>::infinity()),
      vx(m.particles.vx.data()),
      vy(m.particles.vy.data()),
      vz(m.particles.vz.data()),
      wx(m.particles.wx.data()),
      wy(m.particles.wy.data()),
      wz(m.particles.wz.data()),
      inv_mass(m.particles.inv_mass.data()),
      inv_inertia(m.particles.inv_inertia.data()),
      bond_damping_per_s(m.material.bond_damping_per_s),
      E(m.section.E_Pa),
      G(m.section.G_Pa),
      A(m.section.area()),
      I(m.section.I()),
      Ic(m.section.Ic()) {}

namespace {

/// Chord of lane c's beam k, and its squared length.
[[gnu::always_inline]] inline void chord(const BeamChunkInput& in, std::size_t k, int c,
                                         ChordLanes& ch) {
  const std::uint32_t i = in.bi[k], j = in.bj[k];
  ch.dx[c] = in.px[j] - in.px[i];
  ch.dy[c] = in.py[j] - in.py[i];
  ch.dz[c] = in.pz[j] - in.pz[i];
  ch.root[c] = ch.dx[c] * ch.dx[c] + ch.dy[c] * ch.dy[c] + ch.dz[c] * ch.dz[c];
}

/// Lane c of a set of load lanes (BeamChunk, BeamChunkDamping) = loads l (BeamLoads,
/// BondDampingLoads), or += them.
template <class Loads, class Lanes>
[[gnu::always_inline]] inline void store_loads(const Loads& l, int c, Lanes& out) {
  out.fx[c] = l.force_i.x;
  out.fy[c] = l.force_i.y;
  out.fz[c] = l.force_i.z;
  out.tix[c] = l.torque_i.x;
  out.tiy[c] = l.torque_i.y;
  out.tiz[c] = l.torque_i.z;
  out.tjx[c] = l.torque_j.x;
  out.tjy[c] = l.torque_j.y;
  out.tjz[c] = l.torque_j.z;
}
template <class Loads, class Lanes>
[[gnu::always_inline]] inline void add_loads(const Loads& l, int c, Lanes& out) {
  out.fx[c] += l.force_i.x;
  out.fy[c] += l.force_i.y;
  out.fz[c] += l.force_i.z;
  out.tix[c] += l.torque_i.x;
  out.tiy[c] += l.torque_i.y;
  out.tiz[c] += l.torque_i.z;
  out.tjx[c] += l.torque_j.x;
  out.tjy[c] += l.torque_j.y;
  out.tjz[c] += l.torque_j.z;
}

/// Lane c's loads and state from its deformation: what every way of reading a lane shares.
[[gnu::always_inline]] inline void loads_and_state(const BeamChunkInput& in, const BeamDeformation& d,
                                                   double L0, double stiffness_factor, bool intact,
                                                   int c, BeamChunk& out) {
  const double f = stiffness_factor / L0;
  const BeamLoads l = beam_loads(d, L0, {f * in.EA, f * in.EI, f * in.GIc});
  const bool brk = breaks(d, L0, in.bending_factor, in.eps_crit);
  store_loads(l, c, out);
  // 0 / 1 / 2 as arithmetic, not a branch: a branch would guard the fracture test's division,
  // which may trap, and that blocks if-conversion (and so vectorization).
  out.state[c] = static_cast<std::int32_t>(intact) * (1 + static_cast<std::int32_t>(brk));
}

[[gnu::always_inline]] inline void lane(const BeamChunkInput& in, std::size_t k, int c,
                                        const ChordLanes& ch, BeamChunk& out) {
  const std::uint32_t i = in.bi[k], j = in.bj[k];
  const BeamDeformation d = beam_deformation_from_root(
      Vec3{ch.dx[c], ch.dy[c], ch.dz[c]}, ch.root[c], Quat{in.qw[i], in.qx[i], in.qy[i], in.qz[i]},
      Quat{in.qw[j], in.qx[j], in.qy[j], in.qz[j]}, Vec3{in.ax[k], in.ay[k], in.az[k]});
  loads_and_state(in, d, in.rest_length[k], in.stiffness_factor[k], in.intact[k] != 0, c, out);
}

/// Adds lane c's bond damping loads to its totals and keeps them apart in `dmp`.
[[gnu::always_inline]] inline void damping_lane(const BeamChunkInput& in, std::size_t k, int c,
                                                const ChordLanes& ch, BeamChunk& out,
                                                BeamChunkDamping& dmp) {
  const std::uint32_t i = in.bi[k], j = in.bj[k];
  const BondDampingLoads l = bond_damping_loads(
      Vec3{ch.dx[c], ch.dy[c], ch.dz[c]},
      Vec3{in.vx[j] - in.vx[i], in.vy[j] - in.vy[i], in.vz[j] - in.vz[i]},
      Vec3{in.wx[i], in.wy[i], in.wz[i]}, Vec3{in.wx[j], in.wy[j], in.wz[j]},
      bond_damping_coefficient(in.bond_damping_per_s, in.inv_mass[i], in.inv_mass[j]),
      bond_damping_coefficient(in.bond_damping_per_s, in.inv_inertia[i], in.inv_inertia[j]));
  store_loads(l, c, dmp);
  add_loads(l, c, out);
}

/// Lane c of a gathered chunk: the arithmetic of chord() and lane(), in the same order; with
/// kEnergy also its elastic energy, with the (factor / L0) · E · A rounding of beam_stiffness.
template <bool kEnergy>
[[gnu::always_inline]] inline void gathered_lane(const BeamChunkInput& in, const BeamLanes& g,
                                                 const BeamRowLanes& r, int c, BeamChunk& out,
                                                 double* energy_J) {
  const BeamDeformation d = beam_deformation_from_root(
      Vec3{g.dx[c], g.dy[c], g.dz[c]}, g.root[c], Quat{g.qiw[c], g.qix[c], g.qiy[c], g.qiz[c]},
      Quat{g.qjw[c], g.qjx[c], g.qjy[c], g.qjz[c]}, Vec3{r.ax[c], r.ay[c], r.az[c]});
  loads_and_state(in, d, r.L0[c], r.factor[c], r.intact[c] != 0, c, out);
  if constexpr (kEnergy) {
    const double f = static_cast<double>(r.factor[c]) / r.L0[c];
    energy_J[c] = beam_energy_J(d, r.L0[c], {f * in.E * in.A, f * in.E * in.I, f * in.G * in.Ic});
  }
}

/// Gathers the particle data of beams id(c) into `g`, then computes the lanes.
template <bool kEnergy, class BeamId>
[[gnu::always_inline]] inline void gathered_chunk(const BeamChunkInput& in, BeamId id, int count,
                                                  const BeamRowLanes& rows, BeamChunk& out,
                                                  double* energy_J) {
  BeamLanes g;
  for (int c = 0; c < count; ++c) {
    const std::size_t k = id(c);
    std::uint32_t i = in.bi[k], j = in.bj[k];
    // Kept scalar: GCC would vectorize this copy with emulated gathers whose index
    // bookkeeping spills to the stack; an empty asm is opaque to the vectorizer.
    asm("" : "+r"(i), "+r"(j));
    g.dx[c] = in.px[j] - in.px[i];
    g.dy[c] = in.py[j] - in.py[i];
    g.dz[c] = in.pz[j] - in.pz[i];
    g.qiw[c] = in.qw[i]; g.qix[c] = in.qx[i]; g.qiy[c] = in.qy[i]; g.qiz[c] = in.qz[i];
    g.qjw[c] = in.qw[j]; g.qjx[c] = in.qx[j]; g.qjy[c] = in.qy[j]; g.qjz[c] = in.qz[j];
  }
#pragma omp simd
  for (int c = 0; c < count; ++c)
    g.root[c] = g.dx[c] * g.dx[c] + g.dy[c] * g.dy[c] + g.dz[c] * g.dz[c];
  square_roots(g.root, count);
#pragma omp simd
  for (int c = 0; c < count; ++c) gathered_lane<kEnergy>(in, g, rows, c, out, energy_J);
}

/// Consecutive beams k0...: their rows are read in place.
template <bool kEnergy>
[[gnu::always_inline]] inline void chunk_run(const BeamChunkInput& in, std::size_t k0, int count,
                                             BeamChunk& out, double* energy_J) {
  const BeamRowLanes rows{in.ax + k0, in.ay + k0, in.az + k0, in.rest_length + k0,
                          in.stiffness_factor + k0, in.intact + k0};
  gathered_chunk<kEnergy>(in, [k0](int c) -> std::size_t { return k0 + c; }, count, rows, out,
                          energy_J);
}

/// Beams ids[c]: their rows are copied into lanes first.
template <bool kEnergy>
[[gnu::always_inline]] inline void chunk_ids(const BeamChunkInput& in, const std::uint32_t* ids,
                                             int count, BeamChunk& out, double* energy_J) {
  BeamRowCopies copy;
  for (int c = 0; c < count; ++c) {
    const std::uint32_t k = ids[c];
    copy.ax[c] = in.ax[k]; copy.ay[c] = in.ay[k]; copy.az[c] = in.az[k];
    copy.L0[c] = in.rest_length[k];
    copy.factor[c] = in.stiffness_factor[k];
    copy.intact[c] = in.intact[k];
  }
  const BeamRowLanes rows{copy.ax, copy.ay, copy.az, copy.L0, copy.factor, copy.intact};
  gathered_chunk<kEnergy>(in, [ids](int c) -> std::size_t { return ids[c]; }, count, rows, out,
                          energy_J);
}

template <class BeamId>
[[gnu::always_inline]] inline void damped_chunk(const BeamChunkInput& in, BeamId id, int count,
                                                BeamChunk& out, BeamChunkDamping& dmp) {
  ChordLanes ch;
#pragma omp simd
  for (int c = 0; c < count; ++c) chord(in, id(c), c, ch);
  square_roots(ch.root, count);
#pragma omp simd
  for (int c = 0; c < count; ++c) lane(in, id(c), c, ch, out);
  // A loop of its own: fused with the elastic lanes it no longer vectorizes.
#pragma omp simd
  for (int c = 0; c < count; ++c) damping_lane(in, id(c), c, ch, out, dmp);
}

}  // namespace

// AVX2 without FMA (so no contraction: the same bits as the portable clone), picked at load
// time on machines that have it; the default clone runs anywhere.
__attribute__((target_clones("avx2", "default"))) void compute_beam_chunk(
    const BeamChunkInput& in, const std::uint32_t* ids, std::size_t k0, int count,
    BeamChunk& out) {
  if (ids)
    chunk_ids<false>(in, ids, count, out, nullptr);
  else
    chunk_run<false>(in, k0, count, out, nullptr);
}

__attribute__((target_clones("avx2", "default"))) void compute_beam_chunk_with_energy(
    const BeamChunkInput& in, const std::uint32_t* ids, std::size_t k0, int count,
    BeamChunk& out, double* energy_J) {
  if (ids)
    chunk_ids<true>(in, ids, count, out, energy_J);
  else
    chunk_run<true>(in, k0, count, out, energy_J);
}

__attribute__((target_clones("avx2", "default"))) void compute_damped_beam_chunk(
    const BeamChunkInput& in, const std::uint32_t* ids, std::size_t k0, int count,
    BeamChunk& out, BeamChunkDamping& damping) {
  if (ids)
    damped_chunk(in, [ids](int c) -> std::size_t { return ids[c]; }, count, out, damping);
  else
    damped_chunk(in, [k0](int c) -> std::size_t { return k0 + c; }, count, out, damping);
}

}  // namespace brisance
