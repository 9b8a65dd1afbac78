#include <cassert>

#include "engine/model/model.h"

namespace brisance {

// Lists every beam, broken or not: the kernel skips broken ones and rebuilds after compact().
void Adjacency::build(std::size_t n_particles, const BeamStore& beams) {
  // Count → exclusive scan → fill; filling in beam order keeps each particle's list ascending.
  offset.assign(n_particles + 1, 0u);
  for (std::size_t b = 0; b < beams.size(); ++b) {
    assert(beams.i[b] < n_particles && beams.j[b] < n_particles);
    ++offset[beams.i[b] + 1];
    ++offset[beams.j[b] + 1];
  }
  for (std::size_t p = 0; p < n_particles; ++p) offset[p + 1] += offset[p];
  beam.resize(offset[n_particles]);
  is_i_end.resize(offset[n_particles]);
  std::vector<std::uint32_t> next(offset.begin(), offset.end() - 1);
  for (std::size_t b = 0; b < beams.size(); ++b) {
    const std::uint32_t ki = next[beams.i[b]]++;
    beam[ki] = static_cast<std::uint32_t>(b);
    is_i_end[ki] = 1;
    const std::uint32_t kj = next[beams.j[b]]++;
    beam[kj] = static_cast<std::uint32_t>(b);
    is_i_end[kj] = 0;
  }
}

}  // namespace brisance
