#include "engine/kernel/cell_list.h"

#include <algorithm>
#include <cmath>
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
    dims_[0] = dims_[1] = dims_[2] = 0;
    return;
  }
  // Cap the grid so a scattered cloud of fragments cannot make the cell array explode: the
  // cells then grow, which costs time but never correctness.
  constexpr double kMaxCells = 1 << 24;
  double cell = cell_size_m;
  for (;;) {
    double cells = 1;
    for (int a = 0; a < 3; ++a) cells *= std::floor((hi[a] - lo[a]) / cell) + 1;
    if (cells <= kMaxCells) break;
    cell *= 1.5;
  }
  inv_cell_ = 1.0 / cell;
  for (int a = 0; a < 3; ++a) {
    origin_[a] = lo[a];
    dims_[a] = static_cast<int>(std::floor((hi[a] - lo[a]) * inv_cell_)) + 1;
  }
  const std::size_t ncells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  start_.assign(ncells + 1, 0);
  cell_of_.resize(members.size());
  for (std::size_t m = 0; m < members.size(); ++m) {
    const std::uint32_t i = members[m];
    const std::size_t c =
        (static_cast<std::size_t>(coord(p.pz[i], 2)) * dims_[1] + coord(p.py[i], 1)) * dims_[0] +
        coord(p.px[i], 0);
    cell_of_[m] = static_cast<std::uint32_t>(c);
    ++start_[c + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) start_[c + 1] += start_[c];
  sorted_.resize(members.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t m = 0; m < members.size(); ++m) sorted_[fill[cell_of_[m]]++] = members[m];
}

}  // namespace brisance
