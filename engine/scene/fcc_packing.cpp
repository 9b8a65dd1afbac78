#include "engine/scene/fcc_packing.h"

#include <cmath>

namespace brisance {

SphereList fcc_packing(const Domain& domain, double diameter_m) {
  const double r = 0.5 * diameter_m;
  const double a = diameter_m * std::sqrt(2.0);  // cubic cell edge
  // Spheres touching the boundary must count as inside despite rounding in the lattice sums.
  const double eps = 1e-9 * diameter_m;
  const Vec3 origin = domain.kind == ShapeKind::box ? Vec3{r, r, r} : Vec3{0, 0, r};
  const Vec3 lo = domain.lo(), hi = domain.hi();
  const auto first = [&](double l, double o) {
    return static_cast<long>(std::floor((l - o) / a)) - 1;
  };
  const auto last = [&](double h, double o) {
    return static_cast<long>(std::ceil((h - o) / a)) + 1;
  };

  SphereList out;
  // Walk half-cell layers so the output is ordered by z, then y, then x.
  const long kz0 = 2 * first(lo.z, origin.z), kz1 = 2 * last(hi.z, origin.z);
  const long ky0 = 2 * first(lo.y, origin.y), ky1 = 2 * last(hi.y, origin.y);
  const long kx0 = 2 * first(lo.x, origin.x), kx1 = 2 * last(hi.x, origin.x);
  for (long kz = kz0; kz <= kz1; ++kz) {
    for (long ky = ky0; ky <= ky1; ++ky) {
      for (long kx = kx0; kx <= kx1; ++kx) {
        // FCC sites in half-cell units are the integer points with an even coordinate sum.
        if (((kx + ky + kz) % 2 + 2) % 2 != 0) continue;
        const Vec3 c{origin.x + 0.5 * a * kx, origin.y + 0.5 * a * ky, origin.z + 0.5 * a * kz};
        if (domain.depth(c) >= r - eps) out.push_back({c, r});
      }
    }
  }
  return out;
}

}  // namespace brisance
