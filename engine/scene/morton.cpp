#include "engine/scene/morton.h"

#include <algorithm>
#include <numeric>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

namespace brisance {

namespace {

/// Spreads the low 21 bits of v so two zero bits separate each.
std::uint64_t spread3(std::uint64_t v) {
  v &= 0x1FFFFFull;
  v = (v | v << 32) & 0x1F00000000FFFFull;
  v = (v | v << 16) & 0x1F0000FF0000FFull;
  v = (v | v << 8) & 0x100F00F00F00F00Full;
  v = (v | v << 4) & 0x10C30C30C30C30C3ull;
  v = (v | v << 2) & 0x1249249249249249ull;
  return v;
}

std::uint64_t quantize(double v, double lo, double hi) {
  constexpr double kMax = (1u << 21) - 1;
  if (!(hi > lo)) return 0;
  const double t = (v - lo) / (hi - lo) * kMax;
  return static_cast<std::uint64_t>(std::clamp(t, 0.0, kMax));
}

}  // namespace

std::uint64_t morton_key(Vec3 p, Vec3 lo, Vec3 hi) {
  return spread3(quantize(p.x, lo.x, hi.x)) | spread3(quantize(p.y, lo.y, hi.y)) << 1 |
         spread3(quantize(p.z, lo.z, hi.z)) << 2;
}

std::vector<std::uint32_t> morton_order(const ParticleStore& particles) {
  const std::size_t n = particles.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  if (n == 0) return order;
  Vec3 lo = particles.position(0), hi = lo;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 p = particles.position(k);
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  // A cube around the box keeps the curve's cells cubic, so no axis dominates the order.
  const double edge = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  hi = lo + Vec3{edge, edge, edge};
  // Keys in parallel, then a parallel sort of (key, id): ids break ties, so the order is unique
  // and the same for any thread count.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t k = r.begin(); k < r.end(); ++k)
                        keyed[k] = {morton_key(particles.position(k), lo, hi),
                                    static_cast<std::uint32_t>(k)};
                    });
  tbb::parallel_sort(keyed.begin(), keyed.end());
  for (std::size_t k = 0; k < n; ++k) order[k] = keyed[k].second;
  return order;
}

namespace {

/// The beams sorted by (i, j), ties in store order (as BeamStore::sort_by_ends), by a parallel
/// sort of (i, j, index) keys.
void sort_beams_by_ends(BeamStore& beams) {
  const std::size_t nb = beams.size();
  struct Key {
    std::uint64_t ends;
    std::size_t index;
    bool operator<(const Key& o) const { return ends != o.ends ? ends < o.ends : index < o.index; }
  };
  std::vector<Key> keys(nb);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb, 16384),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t b = r.begin(); b < r.end(); ++b)
                        keys[b] = {std::uint64_t{beams.i[b]} << 32 | beams.j[b], b};
                    });
  tbb::parallel_sort(keys.begin(), keys.end());
  std::vector<std::size_t> order(nb);
  for (std::size_t b = 0; b < nb; ++b) order[b] = keys[b].index;
  beams.reorder(order);
}

}  // namespace

std::vector<std::uint32_t> morton_sort(Model& model) {
  std::vector<std::uint32_t> order = morton_order(model.particles);
  model.particles.permute(order);
  model.beams.renumber(order);
  sort_beams_by_ends(model.beams);
  return order;
}

}  // namespace brisance
