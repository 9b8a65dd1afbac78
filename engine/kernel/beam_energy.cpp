#include "engine/kernel/beam_energy.h"

#include "engine/kernel/beam_chunk.h"
#include "engine/kernel/beam_forces.h"
#include "engine/kernel/lane_sqrt.h"

namespace brisance {

namespace {

struct EnergyLanes {
  double dx[kBeamChunk], dy[kBeamChunk], dz[kBeamChunk];
  double root[kBeamChunk];  ///< d·d, then √(d·d)
  double qiw[kBeamChunk], qix[kBeamChunk], qiy[kBeamChunk], qiz[kBeamChunk];
  double qjw[kBeamChunk], qjx[kBeamChunk], qjy[kBeamChunk], qjz[kBeamChunk];
  double ax[kBeamChunk], ay[kBeamChunk], az[kBeamChunk], L0[kBeamChunk], factor[kBeamChunk];
};

/// The section constants as beam_stiffness multiplies them: (factor / L0) · E · A, left to
/// right, not by a precomputed E·A (another rounding).
struct SectionConstants {
  double E, G, A, I, Ic;
};

[[gnu::always_inline]] inline double lane_energy(const EnergyLanes& g, const SectionConstants& s,
                                                 int c) {
  const BeamDeformation d = beam_deformation_from_root(
      Vec3{g.dx[c], g.dy[c], g.dz[c]}, g.root[c], Quat{g.qiw[c], g.qix[c], g.qiy[c], g.qiz[c]},
      Quat{g.qjw[c], g.qjx[c], g.qjy[c], g.qjz[c]}, Vec3{g.ax[c], g.ay[c], g.az[c]});
  const double f = g.factor[c] / g.L0[c];
  return beam_energy_J(d, g.L0[c], {f * s.E * s.A, f * s.E * s.I, f * s.G * s.Ic});
}

}  // namespace

// AVX2 without FMA, as compute_beam_chunk: no contraction, so the bits of the portable clone.
__attribute__((target_clones("avx2", "default"))) void beam_chunk_energies(
    const Model& m, const std::uint32_t* ids, std::size_t k0, int count, double* energy_J) {
  const ParticleStore& p = m.particles;
  const BeamStore& b = m.beams;
  const SectionConstants s{m.section.E_Pa, m.section.G_Pa, m.section.area(), m.section.I(),
                           m.section.Ic()};
  EnergyLanes g;
  for (int c = 0; c < count; ++c) {
    const std::size_t k = ids ? ids[c] : k0 + c;
    std::uint32_t i = b.i[k], j = b.j[k];
    // Kept scalar, as in the beam chunk: GCC's emulated gathers cost more than the copy.
    asm("" : "+r"(i), "+r"(j));
    g.dx[c] = p.px[j] - p.px[i];
    g.dy[c] = p.py[j] - p.py[i];
    g.dz[c] = p.pz[j] - p.pz[i];
    g.qiw[c] = p.qw[i]; g.qix[c] = p.qx[i]; g.qiy[c] = p.qy[i]; g.qiz[c] = p.qz[i];
    g.qjw[c] = p.qw[j]; g.qjx[c] = p.qx[j]; g.qjy[c] = p.qy[j]; g.qjz[c] = p.qz[j];
    g.ax[c] = b.ax[k]; g.ay[c] = b.ay[k]; g.az[c] = b.az[k];
    g.L0[c] = b.rest_length[k];
    g.factor[c] = b.stiffness_factor[k];
  }
#pragma omp simd
  for (int c = 0; c < count; ++c)
    g.root[c] = g.dx[c] * g.dx[c] + g.dy[c] * g.dy[c] + g.dz[c] * g.dz[c];
  square_roots(g.root, count);
#pragma omp simd
  for (int c = 0; c < count; ++c) energy_J[c] = lane_energy(g, s, c);
}

}  // namespace brisance
