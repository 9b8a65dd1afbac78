#pragma once
// Plain records to and from the byte buffers the exchanges send (ranks of one job share one
// architecture, so a trivially copyable struct travels as its bytes).
#include <cstddef>
#include <cstring>
#include <type_traits>
#include <vector>

#include "engine/model/particle_store.h"

namespace brisance::parallel {

template <class T>
std::vector<std::byte> to_bytes(const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  std::vector<std::byte> out(v.size() * sizeof(T));
  if (!v.empty()) std::memcpy(out.data(), v.data(), out.size());
  return out;
}

template <class T>
std::vector<T> from_bytes(const std::vector<std::byte>& b) {
  static_assert(std::is_trivially_copyable_v<T>);
  std::vector<T> out(b.size() / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), b.data(), out.size() * sizeof(T));
  return out;
}

/// Every double array of ParticleStore, for copying whole particles between stores.
inline constexpr int kParticleDoubles = 22;
inline std::vector<double> ParticleStore::*const kParticleDoubleArrays[kParticleDoubles] = {
    &ParticleStore::px,    &ParticleStore::py,       &ParticleStore::pz,
    &ParticleStore::vx,    &ParticleStore::vy,       &ParticleStore::vz,
    &ParticleStore::qw,    &ParticleStore::qx,       &ParticleStore::qy,
    &ParticleStore::qz,    &ParticleStore::wx,       &ParticleStore::wy,
    &ParticleStore::wz,    &ParticleStore::fx,       &ParticleStore::fy,
    &ParticleStore::fz,    &ParticleStore::tx,       &ParticleStore::ty,
    &ParticleStore::tz,    &ParticleStore::inv_mass, &ParticleStore::inv_inertia,
    &ParticleStore::radius};

/// Copies particle `from` of `a` to `to` of `b`, every array.
inline void copy_particle(const ParticleStore& a, std::size_t from, ParticleStore& b,
                          std::size_t to) {
  for (auto member : kParticleDoubleArrays) (b.*member)[to] = (a.*member)[from];
  b.tag[to] = a.tag[from];
  b.region[to] = a.region[from];
}

}  // namespace brisance::parallel
