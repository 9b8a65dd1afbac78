#include "engine/scene/domain.h"

#include <algorithm>
#include <limits>
#include <numbers>

namespace brisance {

Vec3 Domain::lo() const {
  if (kind == ShapeKind::box) return {0, 0, 0};
  return {-radius_m, -radius_m, 0};
}

Vec3 Domain::hi() const {
  if (kind == ShapeKind::box) return size_m;
  return {radius_m, radius_m, length_m};
}

double Domain::depth(Vec3 p) const {
  if (kind == ShapeKind::box) {
    return std::min({p.x, size_m.x - p.x, p.y, size_m.y - p.y, p.z, size_m.z - p.z});
  }
  const double rho = std::sqrt(p.x * p.x + p.y * p.y);
  double d = kind == ShapeKind::disk ? radius_m - rho : std::min({radius_m - rho, p.z, length_m - p.z});
  if (hole_radius_m > 0) d = std::min(d, rho - hole_radius_m);
  return d;
}

double Domain::eroded_volume_m3(double delta_m) const {
  if (kind == ShapeKind::box) {
    const double x = std::max(0.0, size_m.x - 2 * delta_m);
    const double y = std::max(0.0, size_m.y - 2 * delta_m);
    const double z = std::max(0.0, size_m.z - 2 * delta_m);
    return x * y * z;
  }
  const double outer = std::max(0.0, radius_m - delta_m);
  const double inner = hole_radius_m > 0 ? hole_radius_m + delta_m : 0.0;
  // A disk's one layer is not eroded through its faces (see depth()).
  const double len = kind == ShapeKind::disk ? length_m : std::max(0.0, length_m - 2 * delta_m);
  if (outer <= inner) return 0.0;
  return std::numbers::pi * (outer * outer - inner * inner) * len;
}

double Domain::thinnest_m() const {
  if (kind == ShapeKind::box) return std::min({size_m.x, size_m.y, size_m.z});
  const double wall = hole_radius_m > 0 ? radius_m - hole_radius_m : 2 * radius_m;
  return kind == ShapeKind::disk ? wall : std::min(wall, length_m);
}

}  // namespace brisance
