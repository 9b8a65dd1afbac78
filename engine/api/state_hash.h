#pragma once
// Bitwise fingerprint of a particle state, for determinism checks across thread counts.
#include <cstdint>
#include <cstring>

#include "engine/model/particle_store.h"

namespace brisance {

inline std::uint64_t state_hash(const ParticleStore& p) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  auto mix = [&](const std::vector<double>& a) {
    for (double v : a) {
      std::uint64_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      for (int k = 0; k < 8; ++k) h = (h ^ ((bits >> (8 * k)) & 0xff)) * 1099511628211ull;
    }
  };
  for (const auto* a : {&p.px, &p.py, &p.pz, &p.vx, &p.vy, &p.vz, &p.qw, &p.qx, &p.qy, &p.qz})
    mix(*a);
  return h;
}

}  // namespace brisance
