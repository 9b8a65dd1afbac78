#pragma once
// Bitwise fingerprint of a particle state, for determinism checks across thread counts.
#include <cstdint>
#include <cstring>

#include "engine/model/model.h"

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

/// Fingerprint of a scene as built (every particle and beam array except the motion): a
/// resumed run rebuilds the scene from the job and checks it against the checkpoint's.
inline std::uint64_t scene_fingerprint(const Model& m) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const auto& a) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(a.data());
    for (std::size_t k = 0; k < a.size() * sizeof(a[0]); ++k) h = (h ^ bytes[k]) * 1099511628211ull;
  };
  const ParticleStore& p = m.particles;
  for (const auto* a : {&p.px, &p.py, &p.pz, &p.radius, &p.inv_mass, &p.inv_inertia}) mix(*a);
  mix(p.tag);
  mix(p.region);
  const BeamStore& b = m.beams;
  mix(b.i);
  mix(b.j);
  for (const auto* a : {&b.rest_length, &b.ax, &b.ay, &b.az}) mix(*a);
  mix(b.stiffness_factor);
  mix(b.intact);
  return h;
}

}  // namespace brisance
