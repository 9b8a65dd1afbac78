#pragma once
// Particles as a structure of arrays: one contiguous array per scalar component, so the
// integrator streams each array once per step and the compiler can vectorize it. SI units.
#include <cstdint>
#include <vector>

#include "engine/common/vec3.h"

namespace brisance {

/// Bit flags in ParticleStore::tag.
namespace tag {
inline constexpr std::uint32_t free_surface = 1u << 0;  ///< on a free surface: contact candidate
inline constexpr std::uint32_t lost_beam = 1u << 1;     ///< lost at least one beam: contact candidate
inline constexpr std::uint32_t fixed = 1u << 2;         ///< velocity held at zero (clamped)
inline constexpr std::uint32_t quiet = 1u << 3;         ///< in an absorbing (quiet) boundary layer
inline constexpr std::uint32_t load_surface = 1u << 4;  ///< receives a surface load
inline constexpr std::uint32_t contact_candidate = free_surface | lost_beam;

/// Each bit's value, name and meaning, for files that carry the tags (VTK field data).
struct Bit {
  std::uint32_t value;
  const char* name;
  const char* meaning;
};
inline constexpr Bit bits[] = {
    {free_surface, "free_surface", "on a free surface of the scene (contact candidate)"},
    {lost_beam, "lost_beam", "has lost at least one beam (contact candidate)"},
    {fixed, "fixed", "velocity held at zero (clamped)"},
    {quiet, "quiet", "in an absorbing (quiet) boundary layer"},
    {load_surface, "load_surface", "receives a surface load"},
};
}  // namespace tag

struct ParticleStore {
  // State (world frame).
  std::vector<double> px, py, pz;      ///< position, m
  std::vector<double> vx, vy, vz;      ///< velocity, m/s (half-step in the leapfrog)
  std::vector<double> qw, qx, qy, qz;  ///< orientation, body → world
  std::vector<double> wx, wy, wz;      ///< angular velocity, rad/s (half-step)
  std::vector<double> fx, fy, fz;      ///< total force, N
  std::vector<double> tx, ty, tz;      ///< total torque, N·m
  // Constants.
  std::vector<double> inv_mass;     ///< 1/kg (0 for fixed particles)
  std::vector<double> inv_inertia;  ///< 1/(kg·m²) (sphere: I = m d²/10)
  std::vector<double> radius;       ///< m
  std::vector<std::uint32_t> tag;   ///< tag:: flags
  std::vector<std::uint16_t> region;  ///< scene-defined region/band id

  std::size_t size() const { return px.size(); }

  void resize(std::size_t n);
  /// Appends a particle at rest with identity orientation.
  std::size_t add(Vec3 position, double radius_m, double density_kg_m3);
  /// Sets the mass and moment of inertia of particle k, a solid sphere of its radius.
  void set_density(std::size_t k, double density_kg_m3);

  Vec3 position(std::size_t i) const { return {px[i], py[i], pz[i]}; }
  Vec3 velocity(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
  Vec3 angular_velocity(std::size_t i) const { return {wx[i], wy[i], wz[i]}; }
  Quat orientation(std::size_t i) const { return {qw[i], qx[i], qy[i], qz[i]}; }
  double mass(std::size_t i) const { return inv_mass[i] > 0 ? 1.0 / inv_mass[i] : 0.0; }
  void set_position(std::size_t i, Vec3 p) { px[i] = p.x; py[i] = p.y; pz[i] = p.z; }
  void set_velocity(std::size_t i, Vec3 v) { vx[i] = v.x; vy[i] = v.y; vz[i] = v.z; }
  void set_angular_velocity(std::size_t i, Vec3 w) { wx[i] = w.x; wy[i] = w.y; wz[i] = w.z; }
  void set_orientation(std::size_t i, Quat q) { qw[i] = q.w; qx[i] = q.x; qy[i] = q.y; qz[i] = q.z; }

  /// Reorders every array by `order` (new index k holds old particle order[k]).
  void permute(const std::vector<std::uint32_t>& order);

  /// Bytes of state and constants held per particle (for the benchmarks' bytes/particle).
  static constexpr std::size_t bytes_per_particle() {
    return 23 * sizeof(double) + sizeof(std::uint32_t) + sizeof(std::uint16_t);
  }
};

}  // namespace brisance
