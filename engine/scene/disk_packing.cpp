#include "engine/scene/disk_packing.h"

#include <cmath>
#include <numbers>

namespace brisance {

SphereList disk_packing(const Domain& disk, double diameter_m) {
  SphereList out;
  const double r = 0.5 * diameter_m;
  const double row = 0.5 * std::sqrt(3.0) * diameter_m;
  const double z = 0.5 * disk.length_m;
  const double outer = disk.radius_m - r, inner = disk.hole_radius_m > 0 ? disk.hole_radius_m + r : 0.0;
  if (outer < inner) return out;
  const long rows = static_cast<long>(std::floor(outer / row));
  // Tolerance so sites exactly on the limiting circles are kept whatever the rounding.
  const double eps = 1e-12 * disk.radius_m;
  for (long j = -rows; j <= rows; ++j) {
    const double y = j * row;
    const double shift = (j % 2 != 0) ? 0.5 * diameter_m : 0.0;
    const long cols = static_cast<long>(std::ceil(outer / diameter_m)) + 1;
    for (long i = -cols; i <= cols; ++i) {
      const double x = i * diameter_m + shift;
      const double rho = std::hypot(x, y);
      if (rho <= outer + eps && rho >= inner - eps) out.push_back({{x, y, z}, r});
    }
  }
  return out;
}

DiskEstimate estimate_disk(const Domain& disk, double diameter_m) {
  const double r = 0.5 * diameter_m;
  const double outer = disk.radius_m - r;
  const double inner = disk.hole_radius_m > 0 ? disk.hole_radius_m + r : 0.0;
  if (outer <= inner) return {};
  const double density = 2.0 / (std::sqrt(3.0) * diameter_m * diameter_m);
  const double sites = density * std::numbers::pi * (outer * outer - inner * inner);
  // Edge sites (within one diameter of either circle) keep about four of their six neighbours.
  const double edge = density * 2 * std::numbers::pi * (outer + inner) * diameter_m;
  const double beams = 3.0 * sites - 0.5 * edge;
  return {static_cast<std::uint64_t>(std::llround(sites)),
          static_cast<std::uint64_t>(std::llround(std::max(0.0, beams)))};
}

}  // namespace brisance
