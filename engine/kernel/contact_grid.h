#pragma once
// Cell grid over the contact candidates, for the Verlet-list build (DESIGN §3.4). Its geometry is
// CellList's (CellGeometry), so a search visits the same neighbours in the same order: ascending
// cell index, then ascending particle id. Unlike CellList it keeps copies of the
// members' positions and radii in cell order, and hands out each row of three neighbouring cells
// as one contiguous range, so the search streams arrays instead of chasing particle ids.
#include <cstdint>
#include <vector>

#include "engine/kernel/cell_geometry.h"
#include "engine/model/particle_store.h"

namespace brisance {

class ContactGrid {
 public:
  /// Bins `members` (particle ids, ascending) whose positions lie in [lo, hi] into cubic cells of
  /// side >= `cell_size_m`. The per-member cell indices and the copies run in parallel blocks.
  void build(const ParticleStore& p, const std::vector<std::uint32_t>& members, const double lo[3],
             const double hi[3], double cell_size_m);
  /// The same with member m at (x[m], y[m], z[m]) instead of its current position (the contact
  /// lists' reference positions).
  void build(const ParticleStore& p, const std::vector<std::uint32_t>& members, const double* x,
             const double* y, const double* z, const double lo[3], const double hi[3],
             double cell_size_m);

  /// Calls f(s0, s1) for the ranges of cell-ordered slots in the (up to) nine rows of three cells
  /// around (x, y, z), in ascending cell order.
  template <class F>
  void for_each_row_near(double x, double y, double z, F&& f) const {
    if (start_.size() < 2) return;
    const int* dims = geom_.dims;
    const int cx = geom_.coord(x, 0), cy = geom_.coord(y, 1), cz = geom_.coord(z, 2);
    const int x0 = cx > 0 ? cx - 1 : 0, x1 = cx + 1 < dims[0] ? cx + 1 : dims[0] - 1;
    for (int iz = cz - 1; iz <= cz + 1; ++iz) {
      if (iz < 0 || iz >= dims[2]) continue;
      for (int iy = cy - 1; iy <= cy + 1; ++iy) {
        if (iy < 0 || iy >= dims[1]) continue;
        const std::size_t row = geom_.cell(0, iy, iz);
        f(start_[row + x0], start_[row + x1 + 1]);
      }
    }
  }

  // Members in cell order: particle id, position and radius.
  const std::uint32_t* id() const { return id_.data(); }
  const double* x() const { return x_.data(); }
  const double* y() const { return y_.data(); }
  const double* z() const { return z_.data(); }
  const double* r() const { return r_.data(); }
  std::size_t cell_count() const { return start_.empty() ? 0 : start_.size() - 1; }

 private:
  template <class Position>
  void build_at(const ParticleStore& p, const std::vector<std::uint32_t>& members,
                Position&& position, const double lo[3], const double hi[3], double cell_size_m);
  CellGeometry geom_;
  std::vector<std::uint32_t> start_;    ///< exclusive scan of counts, size cells+1
  std::vector<std::uint32_t> cell_of_;  ///< scratch: cell of each member
  std::vector<std::uint32_t> fill_;     ///< scratch: next free slot of each cell
  std::vector<std::uint32_t> member_;   ///< scratch: member index of each slot
  std::vector<std::uint32_t> id_;
  std::vector<double> x_, y_, z_, r_;
};

}  // namespace brisance
