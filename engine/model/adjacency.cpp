#include <algorithm>
#include <cassert>

#include "engine/model/model.h"

namespace brisance {

// Lists every beam, broken or not: the kernel skips broken ones and rebuilds after compact().
void Adjacency::build(std::size_t n_particles, const BeamStore& beams, std::size_t block) {
  assert(block > 0);
  block_particles = block;
  const std::size_t nb = beams.size();
  // Count → exclusive scan → fill, by owner (i end); filling in beam order keeps each
  // particle's list ascending.
  first.assign(n_particles + 1, 0u);
  bool sorted = true;
  for (std::size_t b = 0; b < nb; ++b) {
    assert(beams.i[b] < n_particles && beams.j[b] < n_particles);
    ++first[beams.i[b] + 1];
    if (b > 0 && beams.i[b] < beams.i[b - 1]) sorted = false;
  }
  for (std::size_t p = 0; p < n_particles; ++p) first[p + 1] += first[p];
  order.clear();
  if (!sorted) {
    order.resize(nb);
    std::vector<std::uint32_t> next(first.begin(), first.end() - 1);
    for (std::size_t b = 0; b < nb; ++b) order[next[beams.i[b]]++] = static_cast<std::uint32_t>(b);
  }
  order.shrink_to_fit();
  // Incoming beams per block of their j end, ascending beam id within a block.
  const std::size_t n_blocks = (n_particles + block - 1) / block;
  incoming_offset.assign(n_blocks + 1, 0u);
  for (std::size_t b = 0; b < nb; ++b)
    if (beams.i[b] / block != beams.j[b] / block) ++incoming_offset[beams.j[b] / block + 1];
  for (std::size_t k = 0; k < n_blocks; ++k) incoming_offset[k + 1] += incoming_offset[k];
  incoming.resize(incoming_offset[n_blocks]);
  incoming.shrink_to_fit();
  std::vector<std::uint32_t> next(incoming_offset.begin(), incoming_offset.end() - 1);
  constexpr std::uint32_t kNotCrossing = UINT32_MAX;
  std::vector<std::uint32_t> slot_of(nb, kNotCrossing);
  for (std::size_t b = 0; b < nb; ++b)
    if (beams.i[b] / block != beams.j[b] / block) {
      slot_of[b] = next[beams.j[b] / block]++;
      incoming[slot_of[b]] = static_cast<std::uint32_t>(b);
    }
  // The owners' view: walk each block's owned beams in owner order.
  crossing_offset.assign(n_blocks + 1, 0u);
  crossing_slot.resize(incoming.size());
  crossing_slot.shrink_to_fit();
  std::uint32_t w = 0;
  for (std::size_t c = 0; c < n_blocks; ++c) {
    const std::size_t q1 = std::min(n_particles, (c + 1) * block);
    for (std::uint32_t a = first[c * block]; a < first[q1]; ++a)
      if (const std::uint32_t s = slot_of[owned_beam(a)]; s != kNotCrossing) crossing_slot[w++] = s;
    crossing_offset[c + 1] = w;
  }
}

bool Adjacency::bonded(const BeamStore& beams, std::uint32_t a, std::uint32_t b) const {
  // A beam joining a and b is owned by whichever of them is its i end.
  for (std::uint32_t x = first[a]; x < first[a + 1]; ++x) {
    const std::uint32_t k = owned_beam(x);
    if (beams.j[k] == b && beams.intact[k]) return true;
  }
  for (std::uint32_t x = first[b]; x < first[b + 1]; ++x) {
    const std::uint32_t k = owned_beam(x);
    if (beams.j[k] == a && beams.intact[k]) return true;
  }
  return false;
}

std::size_t Adjacency::bytes() const {
  return sizeof(std::uint32_t) *
         (first.capacity() + order.capacity() + incoming_offset.capacity() + incoming.capacity() +
          crossing_offset.capacity() + crossing_slot.capacity());
}

}  // namespace brisance
