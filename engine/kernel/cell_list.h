#pragma once
// Uniform cell list built by count → exclusive scan → fill (as Cabana's LinkedCellList), over a
// subset of particles. Within a cell, particles keep ascending id order, so every traversal is
// in a fixed order.
#include <cstdint>
#include <vector>

#include "engine/model/particle_store.h"

namespace brisance {

class CellList {
 public:
  /// Bins `members` (particle ids, ascending) into cubic cells of side >= `cell_size_m`.
  void build(const ParticleStore& p, const std::vector<std::uint32_t>& members, double cell_size_m);

  /// Calls f(j) for every member j in the 27 cells around position (x, y, z).
  template <class F>
  void for_each_near(double x, double y, double z, F&& f) const {
    const int cx = coord(x, 0), cy = coord(y, 1), cz = coord(z, 2);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int ix = cx + dx, iy = cy + dy, iz = cz + dz;
          if (ix < 0 || iy < 0 || iz < 0 || ix >= dims_[0] || iy >= dims_[1] || iz >= dims_[2])
            continue;
          const std::size_t c = (static_cast<std::size_t>(iz) * dims_[1] + iy) * dims_[0] + ix;
          for (std::uint32_t s = start_[c]; s < start_[c + 1]; ++s) f(sorted_[s]);
        }
  }
  std::size_t cell_count() const { return start_.empty() ? 0 : start_.size() - 1; }

 private:
  int coord(double v, int axis) const {
    const int c = static_cast<int>((v - origin_[axis]) * inv_cell_);
    return c < 0 ? 0 : (c >= dims_[axis] ? dims_[axis] - 1 : c);
  }
  double origin_[3] = {0, 0, 0};
  double inv_cell_ = 1;
  int dims_[3] = {0, 0, 0};
  std::vector<std::uint32_t> start_;   ///< exclusive scan of counts, size cells+1
  std::vector<std::uint32_t> sorted_;  ///< members grouped by cell
  std::vector<std::uint32_t> cell_of_;  ///< scratch: cell of each member
};

}  // namespace brisance
