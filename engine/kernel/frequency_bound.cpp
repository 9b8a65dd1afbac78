#include "engine/kernel/frequency_bound.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "engine/kernel/beam_forces.h"
#include "engine/kernel/parallel.h"

namespace brisance {

namespace {

/// Particle i's unscaled share of K's diagonal block (6 × 6: translation T, rotation R, their
/// coupling C = [w]×, rows translation) and the sum of its coupling blocks' norms (scaled).
struct EndBlock {
  double T[6] = {}, R[6] = {};  ///< symmetric, packed xx xy xz yy yz zz
  Vec3 w;
  double off = 0;
};

/// S += along·e eᵀ + across·(I − e eᵀ).
void add_axial(double* S, const Vec3& e, double along, double across) {
  const double d = along - across;
  S[0] += across + d * e.x * e.x;
  S[1] += d * e.x * e.y;
  S[2] += d * e.x * e.z;
  S[3] += across + d * e.y * e.y;
  S[4] += d * e.y * e.z;
  S[5] += across + d * e.z * e.z;
}

/// One beam end's diagonal block, e pointing from this end to the other: translation
/// α e eᵀ + 12 EI/L³ (I − e eᵀ), rotation ζ e eᵀ + 4 EI/L (I − e eᵀ), coupling −6 EI/L² [e]×
/// (engine/kernel/beam_forces.cpp, linear_beam, differentiated; EI/L is k.bending).
void add_end(EndBlock& b, const Vec3& e, const BeamStiffness& k, double L) {
  add_axial(b.T, e, k.axial, 12.0 * k.bending / (L * L));
  add_axial(b.R, e, k.torsion, 4.0 * k.bending);
  b.w += (-6.0 * k.bending / L) * e;
}

/// ‖A_ij‖₂ of one beam's scaled coupling block, s = 1/√m and r = 1/√I of each end. In the beam's
/// frame the block is diagonal in the axial (−α) and torsion (−ζ) terms and holds two 2 × 2
/// bending blocks with the singular values of [[−12EI/L³ s_i s_j, 6EI/L² s_i r_j],
/// [−6EI/L² r_i s_j, 2EI/L r_i r_j]].
double coupling_norm(const BeamStiffness& k, double L, double si, double ri, double sj,
                     double rj) {
  const double a = 12.0 * k.bending / (L * L) * si * sj, b = 6.0 * k.bending / L * si * rj,
               c = 6.0 * k.bending / L * ri * sj, d = 2.0 * k.bending * ri * rj;
  const double sum = a * a + b * b + c * c + d * d, det = -a * d + b * c;
  const double bend = std::sqrt(0.5 * (sum + std::sqrt(std::max(0.0, sum * sum - 4 * det * det))));
  return std::max({k.axial * si * sj, k.torsion * ri * rj, bend});
}

double lambda_max_sym3(const double* S) {
  Eigen::Matrix3d M;
  M << S[0], S[1], S[2], S[1], S[3], S[4], S[2], S[4], S[5];
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(M, Eigen::EigenvaluesOnly);
  return es.eigenvalues().maxCoeff();
}

/// λ_max(A_ii) + Σ ‖A_ij‖ of one particle. A_ii = [[T, C], [Cᵀ, R]] (scaled); for a unit (u, v),
/// uᵀTu + 2uᵀCv + vᵀRv ≤ λ_T|u|² + 2‖C‖|u||v| + λ_R|v|², so λ_max(A_ii) is at most the larger
/// eigenvalue of [[λ_T, ‖C‖], [‖C‖, λ_R]]; C sums skew-symmetric −6EI/L²·[e]× terms, so it is
/// [w]× for their w and ‖C‖₂ = |w|.
double row_bound(const EndBlock& b, double inv_mass, double inv_inertia) {
  const double lt = inv_mass * lambda_max_sym3(b.T), lr = inv_inertia * lambda_max_sym3(b.R);
  const double c2 = inv_mass * inv_inertia * dot(b.w, b.w);
  const double mean = 0.5 * (lt + lr), half = 0.5 * (lt - lr);
  return mean + std::sqrt(half * half + c2) + b.off;
}

struct MaxOf {
  double v = 0;
  MaxOf& operator+=(const MaxOf& o) {
    v = std::max(v, o.v);
    return *this;
  }
};

}  // namespace

double beam_frequency_bound_rad_s(const Model& m, const Adjacency& adj,
                                  const std::function<void(double)>& poll) {
  const ParticleStore& p = m.particles;
  const BeamStore& beams = m.beams;
  const std::size_t n = p.size(), block = adj.block_particles;
  if (n == 0 || beams.size() == 0) return 0.0;
  // Each block of particles gathers the beams at its own particles (owned ones, and the
  // incoming ones whose i end lies in another block) into block-local sums, so no block writes
  // another's memory; the maximum does not depend on the order it is taken in.
  auto block_bound = [&](std::size_t p0, std::size_t p1) {
    std::vector<EndBlock> local(p1 - p0);
    auto add_beam = [&](std::uint32_t k, bool to_i, bool to_j) {
      const std::uint32_t i = beams.i[k], j = beams.j[k];
      const double L = beams.rest_length[k];
      const BeamStiffness ks = beam_stiffness(m.section, L, beams.stiffness_factor[k]);
      const Vec3 e{beams.ax[k], beams.ay[k], beams.az[k]};
      const double off = coupling_norm(ks, L, std::sqrt(p.inv_mass[i]), std::sqrt(p.inv_inertia[i]),
                                       std::sqrt(p.inv_mass[j]), std::sqrt(p.inv_inertia[j]));
      if (to_i) {
        add_end(local[i - p0], e, ks, L);
        local[i - p0].off += off;
      }
      if (to_j) {
        add_end(local[j - p0], -e, ks, L);
        local[j - p0].off += off;
      }
    };
    for (std::size_t q = p0; q < p1; ++q)
      for (std::uint32_t a = adj.first[q]; a < adj.first[q + 1]; ++a) {
        const std::uint32_t k = adj.owned_beam(a), j = beams.j[k];
        if (beams.intact[k]) add_beam(k, true, j >= p0 && j < p1);
      }
    const std::size_t c = p0 / block;
    for (std::uint32_t x = adj.incoming_offset[c]; x < adj.incoming_offset[c + 1]; ++x) {
      const std::uint32_t k = adj.incoming[x];
      if (beams.intact[k]) add_beam(k, false, true);
    }
    MaxOf worst;
    for (std::size_t q = p0; q < p1; ++q)
      worst.v = std::max(worst.v, row_bound(local[q - p0], p.inv_mass[q], p.inv_inertia[q]));
    return worst;
  };
  // In rounds of blocks, so that a cancel is heard while a large scene is bounded.
  constexpr std::size_t kBlocksPerRound = 32;
  const std::size_t n_blocks = (n + block - 1) / block;
  MaxOf worst;
  for (std::size_t c0 = 0; c0 < n_blocks; c0 += kBlocksPerRound) {
    if (poll) poll(static_cast<double>(c0) / static_cast<double>(n_blocks));
    const std::size_t p0 = c0 * block, p1 = std::min(n, (c0 + kBlocksPerRound) * block);
    worst += blocked_reduce<MaxOf>(
        p1 - p0, [&](std::size_t a, std::size_t b) { return block_bound(p0 + a, p0 + b); }, block);
  }
  return std::sqrt(std::max(worst.v, 0.0));
}

}  // namespace brisance
