#include "engine/scene/bonds.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "engine/scene/cell_grid.h"
#include "engine/scene/rng.h"

namespace brisance {

void add_bonds(const ParticleStore& particles, double tolerance, BeamStore& beams,
               const StageMonitor& monitor) {
  const std::size_t n = particles.size();
  if (n == 0) return;
  const double r_max = *std::max_element(particles.radius.begin(), particles.radius.end());
  const CellGrid grid(particles.px, particles.py, particles.pz,
                      2.0 * r_max * (1.0 + tolerance + 1e-9));
  // The beams each block of particles owns (i in the block), in the serial loop's order.
  struct Found {
    std::vector<std::uint32_t> i, j;
    std::vector<double> length;
    std::vector<Vec3> direction;
  };
  constexpr std::size_t kBlock = 4096, kBlocksPerPoll = 64;
  const std::size_t n_blocks = (n + kBlock - 1) / kBlock;
  std::vector<Found> found(n_blocks);
  const auto search_block = [&](std::size_t b) {
    Found& out = found[b];
    std::vector<std::uint32_t> near;
    for (std::size_t i = b * kBlock, i1 = std::min(n, (b + 1) * kBlock); i < i1; ++i) {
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
        out.i.push_back(static_cast<std::uint32_t>(i));
        out.j.push_back(j);
        out.length.push_back(len);
        out.direction.push_back((1.0 / len) * d);
      }
    }
  };
  for (std::size_t b0 = 0; b0 < n_blocks; b0 += kBlocksPerPoll) {
    monitor.poll("beams", static_cast<double>(b0) / static_cast<double>(n_blocks));
    const std::size_t b1 = std::min(n_blocks, b0 + kBlocksPerPoll);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(b0, b1, 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t b = r.begin(); b < r.end(); ++b) search_block(b);
                      });
  }
  std::size_t total = beams.size();
  for (const Found& f : found) total += f.i.size();
  beams.reserve(total);
  for (Found& f : found) {
    for (std::size_t k = 0; k < f.i.size(); ++k) beams.add(f.i[k], f.j[k], f.length[k], f.direction[k]);
    f = Found{};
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
