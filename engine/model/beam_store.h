#pragma once
// Beams as a structure of arrays. A beam joins particles i < j; its rest chord direction is
// stored once, in the body frame shared by both ends (every beam is created while all
// particles have the identity orientation, so the two ends' rest directions coincide).
#include <cstdint>
#include <vector>

#include "engine/common/vec3.h"

namespace brisance {

struct BeamStore {
  std::vector<std::uint32_t> i, j;      ///< end particle ids, i < j
  std::vector<double> rest_length;      ///< L0, m
  std::vector<double> ax, ay, az;       ///< rest chord direction i → j, body frame (unit)
  std::vector<float> stiffness_factor;  ///< 1 for normal beams, weak_stiffness_factor for weak ones
  std::vector<std::uint8_t> intact;     ///< 1 while intact; 0 once broken (never restored)

  std::size_t size() const { return i.size(); }
  std::size_t count_intact() const;
  void reserve(std::size_t n);

  void add(std::uint32_t a, std::uint32_t b, double rest_length_m, Vec3 rest_direction,
           float stiffness = 1.0f);
  /// Renumbers particle ids after ParticleStore::permute(order).
  void renumber(const std::vector<std::uint32_t>& order);
  /// Sorts beams by (i, j) so the beam loop walks particles in memory order.
  void sort_by_ends();
  /// Reorders every array: new beam k is old beam order[k].
  void reorder(const std::vector<std::size_t>& order);
  /// Drops broken beams, keeping the order of the intact ones. Returns the number removed.
  std::size_t compact();

  static constexpr std::size_t bytes_per_beam() {
    return 2 * sizeof(std::uint32_t) + 4 * sizeof(double) + sizeof(float) + sizeof(std::uint8_t);
  }
};

/// Section and elastic constants shared by all beams of a scene (SI).
struct BeamSection {
  double E_Pa = 19.7e9;
  double G_Pa = 19.7e9 / 2.4;  ///< E / (2(1+ν))
  double width_m = 1e-4;       ///< side w of the square section
  double area() const { return width_m * width_m; }
  double I() const { return width_m * width_m * width_m * width_m / 12.0; }
  double Ic() const { return width_m * width_m * width_m * width_m / 6.0; }
};

}  // namespace brisance
