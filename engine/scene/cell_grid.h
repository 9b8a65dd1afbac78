#pragma once
// A static uniform cell grid over a set of points, built by count → exclusive scan → fill, for
// the scene builder's neighbour searches (bonds, sampling). Not periodic.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "engine/common/vec3.h"

namespace brisance {

class CellGrid {
 public:
  /// `cell_m` > 0: the grid's cell edge (>= the largest search radius for 27-cell searches).
  CellGrid(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z,
           double cell_m);

  /// Calls f(k) for every point in the 3×3×3 cells around p, cell by cell in a fixed order.
  template <class F>
  void for_each_near(Vec3 p, F&& f) const {
    const int cx = coord(p.x, lo_.x, nx_), cy = coord(p.y, lo_.y, ny_), cz = coord(p.z, lo_.z, nz_);
    for (int iz = std::max(0, cz - 1); iz <= std::min(nz_ - 1, cz + 1); ++iz)
      for (int iy = std::max(0, cy - 1); iy <= std::min(ny_ - 1, cy + 1); ++iy)
        for (int ix = std::max(0, cx - 1); ix <= std::min(nx_ - 1, cx + 1); ++ix) {
          const std::size_t c = (static_cast<std::size_t>(iz) * ny_ + iy) * nx_ + ix;
          for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) f(item_[k]);
        }
  }

 private:
  int coord(double v, double lo, int n) const {
    const int c = static_cast<int>((v - lo) / cell_);
    return c < 0 ? 0 : (c >= n ? n - 1 : c);
  }
  double cell_;
  Vec3 lo_;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<std::uint32_t> start_, item_;
};

}  // namespace brisance
