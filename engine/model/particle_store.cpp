#include "engine/model/particle_store.h"

#include <cassert>
#include <numbers>

namespace brisance {

namespace {

template <class T>
void permute_array(std::vector<T>& a, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = a[order[k]];
  a.swap(out);
}

}  // namespace

void ParticleStore::resize(std::size_t n) {
  for (auto* a : {&px, &py, &pz, &vx, &vy, &vz, &qx, &qy,       &qz,          &wx,    &wy,
                  &wz, &fx, &fy, &fz, &tx, &ty, &tz, &inv_mass, &inv_inertia, &radius})
    a->resize(n, 0.0);
  qw.resize(n, 1.0);  // new particles start with the identity orientation
  tag.resize(n, 0u);
  region.resize(n, 0u);
}

std::size_t ParticleStore::add(Vec3 position, double radius_m, double density_kg_m3) {
  const std::size_t k = size();
  resize(k + 1);
  set_position(k, position);
  radius[k] = radius_m;
  set_density(k, density_kg_m3);
  return k;
}

void ParticleStore::set_density(std::size_t k, double density_kg_m3) {
  const double d = 2.0 * radius[k];
  const double mass_kg = density_kg_m3 * std::numbers::pi * d * d * d / 6.0;
  const double inertia_kg_m2 = mass_kg * d * d / 10.0;  // solid sphere, 2/5 m r²
  inv_mass[k] = mass_kg > 0 ? 1.0 / mass_kg : 0.0;
  inv_inertia[k] = inertia_kg_m2 > 0 ? 1.0 / inertia_kg_m2 : 0.0;
}

void ParticleStore::permute(const std::vector<std::uint32_t>& order) {
  assert(order.size() == size());
  for (auto* a : {&px, &py, &pz, &vx, &vy, &vz, &qw, &qx, &qy,       &qz,          &wx,
                  &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &inv_mass, &inv_inertia, &radius})
    permute_array(*a, order);
  permute_array(tag, order);
  permute_array(region, order);
}

}  // namespace brisance
