#include "engine/kernel/contact_grid.h"

#include "engine/kernel/parallel.h"

namespace brisance {

template <class Position>
void ContactGrid::build_at(const ParticleStore& p, const std::vector<std::uint32_t>& members,
                           Position&& position, const double lo[3], const double hi[3],
                           double cell_size_m) {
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
      double c[3];
      position(m, c);
      cell_of_[m] = static_cast<std::uint32_t>(geom_.cell_of(c[0], c[1], c[2]));
    }
  });
  // Counting sort, stable in member order. Serial: one increment per member and one add per
  // cell, a small share of the search that follows.
  start_.assign(ncells + 1, 0);
  for (std::size_t m = 0; m < nm; ++m) ++start_[cell_of_[m] + 1];
  for (std::size_t c = 0; c < ncells; ++c) start_[c + 1] += start_[c];
  member_.resize(nm);
  fill_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t m = 0; m < nm; ++m) member_[fill_[cell_of_[m]]++] = static_cast<std::uint32_t>(m);
  id_.resize(nm);
  x_.resize(nm);
  y_.resize(nm);
  z_.resize(nm);
  r_.resize(nm);
  for_blocks(nm, [&](std::size_t s0, std::size_t s1) {
    for (std::size_t s = s0; s < s1; ++s) {
      const std::uint32_t m = member_[s], i = members[m];
      double c[3];
      position(m, c);
      id_[s] = i;
      x_[s] = c[0];
      y_[s] = c[1];
      z_[s] = c[2];
      r_[s] = p.radius[i];
    }
  });
}

void ContactGrid::build(const ParticleStore& p, const std::vector<std::uint32_t>& members,
                        const double lo[3], const double hi[3], double cell_size_m) {
  build_at(
      p, members,
      [&](std::size_t m, double c[3]) {
        const std::uint32_t i = members[m];
        c[0] = p.px[i], c[1] = p.py[i], c[2] = p.pz[i];
      },
      lo, hi, cell_size_m);
}

void ContactGrid::build(const ParticleStore& p, const std::vector<std::uint32_t>& members,
                        const double* x, const double* y, const double* z, const double lo[3],
                        const double hi[3], double cell_size_m) {
  build_at(
      p, members, [&](std::size_t m, double c[3]) { c[0] = x[m], c[1] = y[m], c[2] = z[m]; }, lo,
      hi, cell_size_m);
}

}  // namespace brisance
