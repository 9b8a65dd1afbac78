#pragma once
// Uniform cell list built by count → exclusive scan → fill (as Cabana's LinkedCellList), over a
// subset of particles. Within a cell, particles keep ascending id order, so every traversal is
// in a fixed order.
#include <cstdint>
#include <vector>

#include "engine/kernel/cell_geometry.h"
#include "engine/model/particle_store.h"

namespace brisance {

class CellList {
 public:
  /// Bins `members` (particle ids, ascending) into cubic cells of side >= `cell_size_m`.
  void build(const ParticleStore& p, const std::vector<std::uint32_t>& members, double cell_size_m);

  /// Calls f(j) for every member j in the 27 cells around position (x, y, z).
  template <class F>
  void for_each_near(double x, double y, double z, F&& f) const {
    const int* dims = geom_.dims;
    const int cx = geom_.coord(x, 0), cy = geom_.coord(y, 1), cz = geom_.coord(z, 2);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int ix = cx + dx, iy = cy + dy, iz = cz + dz;
          if (ix < 0 || iy < 0 || iz < 0 || ix >= dims[0] || iy >= dims[1] || iz >= dims[2])
            continue;
          const std::size_t c = geom_.cell(ix, iy, iz);
          for (std::uint32_t s = start_[c]; s < start_[c + 1]; ++s) f(sorted_[s]);
        }
  }
  std::size_t cell_count() const { return start_.empty() ? 0 : start_.size() - 1; }

 private:
  CellGeometry geom_;
  std::vector<std::uint32_t> start_;   ///< exclusive scan of counts, size cells+1
  std::vector<std::uint32_t> sorted_;  ///< members grouped by cell
  std::vector<std::uint32_t> cell_of_;  ///< scratch: cell of each member
};

}  // namespace brisance
