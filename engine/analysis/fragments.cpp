// Connected components over intact beams (DESIGN §4): union–find with path halving and union
// by size; ids are dense and numbered by each fragment's lowest particle index, so the labels
// do not depend on beam order.
#include <numeric>
#include <string>

#include "engine/analysis/fit_api.h"
#include "engine/common/error.h"

namespace brisance::analysis {

FragmentLabels label_fragments(std::size_t n_particles, const std::uint32_t* end_i,
                               const std::uint32_t* end_j, const std::uint8_t* intact,
                               std::size_t n_beams) {
  std::vector<std::uint32_t> parent(n_particles);
  std::vector<std::uint32_t> rank_size(n_particles, 1);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t a) {
    while (parent[a] != a) {
      parent[a] = parent[parent[a]];
      a = parent[a];
    }
    return a;
  };
  for (std::size_t b = 0; b < n_beams; ++b) {
    if (intact && !intact[b]) continue;
    const std::uint32_t i = end_i[b], j = end_j[b];
    if (i >= n_particles || j >= n_particles)
      throw InputError("beams/" + std::to_string(b),
                       "beam " + std::to_string(b) + " joins particle " +
                           std::to_string(i >= n_particles ? i : j) + ", but there are only " +
                           std::to_string(n_particles) + " particles");
    std::uint32_t a = find(i), c = find(j);
    if (a == c) continue;
    if (rank_size[a] < rank_size[c]) std::swap(a, c);
    parent[c] = a;
    rank_size[a] += rank_size[c];
  }
  FragmentLabels out;
  out.fragment_of.assign(n_particles, 0);
  std::vector<std::uint32_t> id_of_root(n_particles, UINT32_MAX);
  for (std::size_t p = 0; p < n_particles; ++p) {
    const std::uint32_t r = find(static_cast<std::uint32_t>(p));
    if (id_of_root[r] == UINT32_MAX) {
      id_of_root[r] = static_cast<std::uint32_t>(out.size.size());
      out.size.push_back(0);
    }
    out.fragment_of[p] = id_of_root[r];
    ++out.size[id_of_root[r]];
  }
  return out;
}

}  // namespace brisance::analysis
