#include "engine/kernel/contact_grid.h"

#include "engine/kernel/parallel.h"

namespace brisance {

void ContactGrid::build(const ParticleStore& p, const std::vector<std::uint32_t>& members,
                        const double lo[3], const double hi[3], double cell_size_m) {
  const std::size_t nm = members.size();
  if (nm == 0) {
    start_.assign(1, 0);
    id_.clear();
    geom_.clear();
    return;
  }
  geom_.fit(lo, hi, cell_size_m);
  const std::size_t ncells = geom_.cell_count();
  cell_of_.resize(nm);
  for_blocks(nm, [&](std::size_t m0, std::size_t m1) {
    for (std::size_t m = m0; m < m1; ++m) {
      const std::uint32_t i = members[m];
      cell_of_[m] = static_cast<std::uint32_t>(geom_.cell_of(p.px[i], p.py[i], p.pz[i]));
    }
  });
  // Counting sort, stable in member order. Serial: one increment per member and one add per
  // cell, a small share of the search that follows.
  start_.assign(ncells + 1, 0);
  for (std::size_t m = 0; m < nm; ++m) ++start_[cell_of_[m] + 1];
  for (std::size_t c = 0; c < ncells; ++c) start_[c + 1] += start_[c];
  id_.resize(nm);
  fill_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t m = 0; m < nm; ++m) id_[fill_[cell_of_[m]]++] = members[m];
  x_.resize(nm);
  y_.resize(nm);
  z_.resize(nm);
  r_.resize(nm);
  for_blocks(nm, [&](std::size_t s0, std::size_t s1) {
    for (std::size_t s = s0; s < s1; ++s) {
      const std::uint32_t i = id_[s];
      x_[s] = p.px[i];
      y_[s] = p.py[i];
      z_[s] = p.pz[i];
      r_[s] = p.radius[i];
    }
  });
}

}  // namespace brisance
