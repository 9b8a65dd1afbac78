#include "engine/kernel/cell_list.h"

#include <algorithm>
#include <limits>

namespace brisance {

void CellList::build(const ParticleStore& p, const std::vector<std::uint32_t>& members,
                     double cell_size_m) {
  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  for (std::uint32_t i : members) {
    const double c[3] = {p.px[i], p.py[i], p.pz[i]};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c[a]);
      hi[a] = std::max(hi[a], c[a]);
    }
  }
  if (members.empty()) {
    start_.assign(1, 0);
    sorted_.clear();
    geom_.clear();
    return;
  }
  geom_.fit(lo, hi, cell_size_m);
  const std::size_t ncells = geom_.cell_count();
  start_.assign(ncells + 1, 0);
  cell_of_.resize(members.size());
  for (std::size_t m = 0; m < members.size(); ++m) {
    const std::uint32_t i = members[m];
    const std::size_t c = geom_.cell_of(p.px[i], p.py[i], p.pz[i]);
    cell_of_[m] = static_cast<std::uint32_t>(c);
    ++start_[c + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) start_[c + 1] += start_[c];
  sorted_.resize(members.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t m = 0; m < members.size(); ++m) sorted_[fill[cell_of_[m]]++] = members[m];
}

}  // namespace brisance
