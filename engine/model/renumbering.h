#pragma once
// A map of particle indices from one layout of a store to another, for whatever holds particle
// ids (loads, lists) when the particles are split over ranks or the local layout changes.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace brisance {

struct ParticleRenumbering {
  static constexpr std::uint32_t kDropped = UINT32_MAX;
  /// new_index[old]: the particle's index in the new layout, or kDropped when it is not kept.
  std::vector<std::uint32_t> new_index;

  std::uint32_t operator()(std::uint32_t old) const {
    return old < new_index.size() ? new_index[old] : kDropped;
  }

  /// Renumbers `ids` in place, dropping the ids not kept (the order of the kept ones is kept);
  /// returns the positions in the old list of the entries kept, for lists held beside it.
  std::vector<std::size_t> apply(std::vector<std::uint32_t>& ids) const {
    std::vector<std::size_t> kept;
    std::size_t w = 0;
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const std::uint32_t n = (*this)(ids[k]);
      if (n == kDropped) continue;
      kept.push_back(k);
      ids[w++] = n;
    }
    ids.resize(w);
    return kept;
  }
};

/// Keeps the entries of `v` at `kept` (ascending positions, from ParticleRenumbering::apply).
template <class T>
void keep_entries(std::vector<T>& v, const std::vector<std::size_t>& kept) {
  for (std::size_t w = 0; w < kept.size(); ++w) v[w] = v[kept[w]];
  v.resize(kept.size());
}

}  // namespace brisance
