#include "engine/scene/packing_measure.h"

#include <algorithm>
#include <numbers>

#include "engine/scene/cell_grid.h"
#include "engine/scene/rng.h"

namespace brisance {

PackingFraction measure_packing_fraction(const ParticleStore& particles, const Domain& domain,
                                         double d_max_m, std::uint64_t seed, std::size_t samples) {
  PackingFraction out;
  const std::size_t n = particles.size();
  const double volume = domain.volume_m3();
  if (n == 0 || volume <= 0) return out;
  double solid = 0;
  for (const double r : particles.radius) solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  out.global = solid / volume;

  double depth = 2.0 * d_max_m;
  if (domain.eroded_volume_m3(depth) <= 0.0) depth = 0.0;
  out.interior_depth_m = depth;
  const double r_max = *std::max_element(particles.radius.begin(), particles.radius.end());
  const CellGrid grid(particles.px, particles.py, particles.pz, 2.0 * r_max);
  SceneRng rng(seed, RngStream::sampling);
  const Vec3 lo = domain.lo(), hi = domain.hi();
  std::size_t inside = 0, taken = 0;
  // Rejection sampling of the eroded region; the attempt cap only matters for slivers.
  for (std::size_t attempt = 0; taken < samples && attempt < 100 * samples; ++attempt) {
    const Vec3 p{lo.x + rng.uniform() * (hi.x - lo.x), lo.y + rng.uniform() * (hi.y - lo.y),
                 lo.z + rng.uniform() * (hi.z - lo.z)};
    if (domain.depth(p) < depth) continue;
    ++taken;
    bool hit = false;
    grid.for_each_near(p, [&](std::uint32_t k) {
      if (hit) return;
      const Vec3 d = particles.position(k) - p;
      hit = dot(d, d) < particles.radius[k] * particles.radius[k];
    });
    inside += hit ? 1 : 0;
  }
  out.interior = taken > 0 ? static_cast<double>(inside) / static_cast<double>(taken) : 0.0;
  return out;
}

}  // namespace brisance
