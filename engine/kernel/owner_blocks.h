#pragma once
// Walks beams through an Adjacency's owner blocks (see Adjacency in engine/model/model.h).
// Phase 1, per particle block: each particle's owned beams in order; the block may write only
// its own particles. Phase 2, after all of phase 1: each block's incoming beams, for their j
// ends. Both phases use the same fixed blocks, so every per-particle sum has one order.
#include <cstddef>

#include "engine/kernel/parallel.h"
#include "engine/model/model.h"

namespace brisance {

/// `own(p0, p1)` runs phase 1 on particles [p0, p1) and returns a T (combined in block order);
/// `incoming(p0, p1, x0, x1)` runs phase 2 on adj.incoming[x0, x1), whose j ends lie in [p0, p1).
template <class T, class Own, class Incoming>
T owner_pass(const Adjacency& adj, std::size_t n_particles, Own&& own, Incoming&& incoming) {
  const std::size_t block = adj.block_particles;
  T s = blocked_reduce<T>(n_particles, own, block);
  for_blocks(
      adj.blocks(),
      [&](std::size_t c0, std::size_t c1) {
        for (std::size_t c = c0; c < c1; ++c)
          if (adj.incoming_offset[c] < adj.incoming_offset[c + 1])
            incoming(c * block, std::min(n_particles, (c + 1) * block), adj.incoming_offset[c],
                     adj.incoming_offset[c + 1]);
      },
      1);
  return s;
}

}  // namespace brisance
