#pragma once
// Walks beams through an Adjacency's owner blocks (see Adjacency in engine/model/model.h).
// Phase 1, per particle block: each particle's owned beams in order; the block may write only
// its own particles. Phase 2, after all of phase 1: each block's incoming beams, for their j
// ends. Both phases use the same fixed blocks, so every per-particle sum has one order.
#include <cstddef>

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

}  // namespace brisance
