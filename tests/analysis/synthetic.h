#pragma once
// Fragment lists sampled from a known law, for recovery tests and the benchmark.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace brisance::analysis::testing {

struct TrueLaw {
  bool crushing = false;  ///< Eq. 3.1 (C1 s^-beta) instead of Eq. 3.2 (C1 s^-alpha e^{-s/s_f})
  double C1 = 1e5, C2 = 1e4, C3 = 1e-2;
  double alpha = 5.0 / 3, beta = 2.5, s_f = 10, s_i = 1e3, s_b = 1e5;
  double n(double s) const {
    const double f = crushing ? C1 * std::pow(s, -beta) : C1 * std::pow(s, -alpha) * std::exp(-s / s_f);
    return f + C2 * std::pow(s, -alpha) * std::exp(-s / s_i) + C3 * std::exp(-s / s_b);
  }
};

/// Poisson counts for every integer s ≤ s_cut, and above it only boulders (geometric sizes):
/// the other terms are below e^-40 there.
inline std::vector<std::uint64_t> sample_fragments(const TrueLaw& law, std::uint64_t seed,
                                                   double scale = 1.0) {
  std::mt19937_64 rng(seed);
  std::vector<std::uint64_t> sizes;
  const std::uint64_t s_cut = static_cast<std::uint64_t>(40 * law.s_i);
  for (std::uint64_t s = 1; s <= s_cut; ++s) {
    const double mu = scale * law.n(static_cast<double>(s));
    if (mu <= 0) continue;
    std::poisson_distribution<std::uint64_t> pois(mu);
    const std::uint64_t k = pois(rng);
    for (std::uint64_t i = 0; i < k; ++i) sizes.push_back(s);
  }
  // Σ_{s > s_cut} C3 e^{-s/s_b} = C3 q^{s_cut+1} / (1 − q), q = e^{-1/s_b}.
  const double q = std::exp(-1 / law.s_b);
  const double mu_tail = scale * law.C3 * std::pow(q, s_cut + 1.0) / (1 - q);
  std::poisson_distribution<std::uint64_t> pois(mu_tail);
  std::exponential_distribution<double> ex(1 / law.s_b);
  const std::uint64_t k = pois(rng);
  for (std::uint64_t i = 0; i < k; ++i)
    sizes.push_back(s_cut + 1 + static_cast<std::uint64_t>(std::floor(ex(rng))));
  return sizes;
}

}  // namespace brisance::analysis::testing
