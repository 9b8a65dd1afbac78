#include "engine/scene/cell_grid.h"

#include <algorithm>
#include <cmath>

namespace brisance {

CellGrid::CellGrid(const std::vector<double>& x, const std::vector<double>& y,
                   const std::vector<double>& z, double cell_m)
    : cell_(cell_m) {
  const std::size_t n = x.size();
  if (n == 0) {
    start_.assign(2, 0);
    return;
  }
  Vec3 hi{x[0], y[0], z[0]};
  lo_ = hi;
  for (std::size_t k = 0; k < n; ++k) {
    lo_ = {std::min(lo_.x, x[k]), std::min(lo_.y, y[k]), std::min(lo_.z, z[k])};
    hi = {std::max(hi.x, x[k]), std::max(hi.y, y[k]), std::max(hi.z, z[k])};
  }
  // Cap the cell count near 4 per point so a sparse scene cannot ask for a huge grid.
  const double limit = 4.0 * static_cast<double>(n) + 64.0;
  for (;;) {
    nx_ = static_cast<int>((hi.x - lo_.x) / cell_) + 1;
    ny_ = static_cast<int>((hi.y - lo_.y) / cell_) + 1;
    nz_ = static_cast<int>((hi.z - lo_.z) / cell_) + 1;
    if (static_cast<double>(nx_) * ny_ * nz_ <= limit) break;
    cell_ *= 1.25;
  }
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_ * nz_;
  std::vector<std::uint32_t> cell_of(n);
  start_.assign(cells + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t c =
        (static_cast<std::size_t>(coord(z[k], lo_.z, nz_)) * ny_ + coord(y[k], lo_.y, ny_)) * nx_ +
        coord(x[k], lo_.x, nx_);
    cell_of[k] = static_cast<std::uint32_t>(c);
    ++start_[c + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  item_.resize(n);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t k = 0; k < n; ++k) item_[fill[cell_of[k]]++] = static_cast<std::uint32_t>(k);
}

}  // namespace brisance
