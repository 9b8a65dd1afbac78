#pragma once
// Walks beams through an Adjacency's owner blocks (see Adjacency in engine/model/model.h).
// Phase 1, per particle block: each particle's owned beams in order; the block may write only
// its own particles. Phase 2, after all of phase 1: each block's incoming beams, for their j
// ends. Both phases use the same fixed blocks, so every per-particle sum has one order.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/common/vec3.h"
#include "engine/kernel/parallel.h"
#include "engine/model/model.h"

namespace brisance {

/// `own(p0, p1)` runs phase 1 on particles [p0, p1) and returns a Part (combined into the T in
/// block order); `incoming(p0, p1, x0, x1)` runs phase 2 on adj.incoming[x0, x1), whose j ends lie
/// in [p0, p1). Both phases visit the blocks of [begin, end) only (the owned particles; `begin`
/// a multiple of the block size).
template <class T, class Part = T, class Own, class Incoming>
T owner_pass(const Adjacency& adj, std::size_t begin, std::size_t end, Own&& own,
             Incoming&& incoming) {
  const std::size_t block = adj.block_particles;
  T s = blocked_reduce_in<T, Part>(begin, end, own, block);
  const std::size_t c_begin = begin / block;
  const std::size_t c_end = std::min(adj.blocks(), (end + block - 1) / block);
  for_blocks_in(
      c_begin, std::max(c_begin, c_end),
      [&](std::size_t c0, std::size_t c1) {
        for (std::size_t c = c0; c < c1; ++c)
          if (adj.incoming_offset[c] < adj.incoming_offset[c + 1])
            incoming(c * block, std::min(end, (c + 1) * block), adj.incoming_offset[c],
                     adj.incoming_offset[c + 1]);
      },
      1);
  return s;
}

/// y = −(the loads the intact beams put on their ends) for a linear beam operator (stiffness,
/// bond damping) applied matrix-free to x: `beam_loads(k, fi, ti, tj)` gives beam k's force on
/// i (−fi on j) and its torques on i and j. y has 6 entries per particle (force, torque) and is
/// assembled by the owner pass, so each entry sums its beams in one fixed order.
template <class BeamLoads>
void assemble_minus_beam_loads(const BeamStore& b, const Adjacency& adj, std::size_t np,
                               std::vector<double>& y, BeamLoads&& beam_loads) {
  y.resize(6 * np);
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
        Vec3 fi, ti, tj;
        beam_loads(k, fi, ti, tj);
        sub(&y[6 * q], fi, ti);
        if (j >= p0 && j < p1) sub(&y[6 * j], -fi, tj);
      }
    return 0.0;
  };
  auto incoming = [&](std::size_t, std::size_t, std::uint32_t x0, std::uint32_t x1) {
    for (std::uint32_t a = x0; a < x1; ++a) {
      const std::uint32_t k = adj.incoming[a];
      if (!b.intact[k]) continue;
      Vec3 fi, ti, tj;
      beam_loads(k, fi, ti, tj);
      sub(&y[6 * b.j[k]], -fi, tj);
    }
  };
  owner_pass<double>(adj, 0, np, own, incoming);
}

}  // namespace brisance
