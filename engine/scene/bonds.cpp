#include "engine/scene/bonds.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "engine/scene/cell_grid.h"
#include "engine/scene/rng.h"

namespace brisance {

void add_bonds(const ParticleStore& particles, double tolerance, BeamStore& beams) {
  const std::size_t n = particles.size();
  if (n == 0) return;
  const double r_max = *std::max_element(particles.radius.begin(), particles.radius.end());
  const CellGrid grid(particles.px, particles.py, particles.pz,
                      2.0 * r_max * (1.0 + tolerance + 1e-9));
  std::vector<std::uint32_t> near;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 pi = particles.position(i);
    near.clear();
    grid.for_each_near(pi, [&](std::uint32_t j) {
      if (j <= i) return;
      // The 1e-9 lets touching pairs (distance = r_i + r_j up to rounding) bond at tolerance 0.
      const double reach = (particles.radius[i] + particles.radius[j]) * (1.0 + tolerance + 1e-9);
      const Vec3 d = particles.position(j) - pi;
      if (dot(d, d) < reach * reach) near.push_back(j);
    });
    std::sort(near.begin(), near.end());
    for (const std::uint32_t j : near) {
      const Vec3 d = particles.position(j) - pi;
      const double len = norm(d);
      if (len <= 0) continue;  // coincident centres: no direction to bond along
      beams.add(static_cast<std::uint32_t>(i), j, len, (1.0 / len) * d);
    }
  }
}

std::size_t choose_weak_beams(BeamStore& beams, double fraction, double weak_stiffness,
                              std::uint64_t seed) {
  const std::size_t n = beams.size();
  const auto k = static_cast<std::size_t>(std::llround(fraction * static_cast<double>(n)));
  if (k == 0) return 0;
  SceneRng rng(seed, RngStream::weak_beams);
  std::vector<std::uint32_t> ids(n);
  std::iota(ids.begin(), ids.end(), 0u);
  // Partial Fisher–Yates: the first k entries are a uniform random k-subset.
  for (std::size_t a = 0; a < k; ++a) {
    const std::size_t b = a + rng.below(n - a);
    std::swap(ids[a], ids[b]);
    beams.stiffness_factor[ids[a]] = static_cast<float>(weak_stiffness);
  }
  return k;
}

}  // namespace brisance
