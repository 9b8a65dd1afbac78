#pragma once
// The geometry of a uniform cell grid, shared by the contact search's ContactGrid and the
// reference CellList so both visit the same cells in the same order: origin at the members'
// lower corner, cubic cells of at least the requested side, grown ×1.5 until the grid has at
// most 2^24 cells (a scattered cloud of fragments then costs time, never memory or
// correctness), coordinates clamped into the grid, cells numbered x fastest.
#include <cmath>
#include <cstddef>

namespace brisance {

struct CellGeometry {
  double origin[3] = {0, 0, 0};
  double inv_cell = 1;
  int dims[3] = {0, 0, 0};

  /// Fits the grid to the bounds [lo, hi] of the members' positions.
  void fit(const double lo[3], const double hi[3], double cell_size_m) {
    constexpr double kMaxCells = 1 << 24;
    double cell = cell_size_m;
    for (;;) {
      double cells = 1;
      for (int a = 0; a < 3; ++a) cells *= std::floor((hi[a] - lo[a]) / cell) + 1;
      if (cells <= kMaxCells) break;
      cell *= 1.5;
    }
    inv_cell = 1.0 / cell;
    for (int a = 0; a < 3; ++a) {
      origin[a] = lo[a];
      dims[a] = static_cast<int>(std::floor((hi[a] - lo[a]) * inv_cell)) + 1;
    }
  }
  void clear() { dims[0] = dims[1] = dims[2] = 0; }
  std::size_t cell_count() const { return static_cast<std::size_t>(dims[0]) * dims[1] * dims[2]; }
  int coord(double v, int axis) const {
    const int c = static_cast<int>((v - origin[axis]) * inv_cell);
    return c < 0 ? 0 : (c >= dims[axis] ? dims[axis] - 1 : c);
  }
  std::size_t cell(int ix, int iy, int iz) const {
    return (static_cast<std::size_t>(iz) * dims[1] + iy) * dims[0] + ix;
  }
  std::size_t cell_of(double x, double y, double z) const {
    return cell(coord(x, 0), coord(y, 1), coord(z, 2));
  }
};

}  // namespace brisance
