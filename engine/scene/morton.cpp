#include "engine/scene/morton.h"

#include <algorithm>
#include <numeric>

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
  std::vector<std::uint64_t> key(n);
  for (std::size_t k = 0; k < n; ++k) key[k] = morton_key(particles.position(k), lo, hi);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return key[a] != key[b] ? key[a] < key[b] : a < b;
  });
  return order;
}

std::vector<std::uint32_t> morton_sort(Model& model) {
  std::vector<std::uint32_t> order = morton_order(model.particles);
  model.particles.permute(order);
  model.beams.renumber(order);
  model.beams.sort_by_ends();
  return order;
}

}  // namespace brisance
