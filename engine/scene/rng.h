#pragma once
// Seeded random streams for scene building. Each consumer gets its own stream derived from the
// job seed, so e.g. the weak-beam choice does not shift when the packing draws more numbers.
// The uniform draw is written out (not std::uniform_real_distribution) so the sequence is the
// same with every standard library.
#include <cstdint>
#include <random>

namespace brisance {

/// Stream ids; values are part of the reproducibility contract (changing one changes scenes).
enum class RngStream : std::uint64_t { packing = 1, weak_beams = 2, sampling = 3 };

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

class SceneRng {
 public:
  SceneRng(std::uint64_t seed, RngStream stream)
      : engine_(splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(stream)))) {}
  /// Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform integer in [0, n), n > 0 (rejection sampling: unbiased).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t x;
    do x = engine_();
    while (x >= limit);
    return x % n;
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace brisance
