#pragma once
// A scene's discrete model: particles, beams, and the constants the kernel needs.
#include "engine/model/beam_store.h"
#include "engine/model/particle_store.h"

namespace brisance {

struct Material {
  double E_Pa = 19.7e9;
  double nu = 0.2;
  double density_kg_m3 = 2400;
  double strain_threshold = 3e-4;  ///< ε_crit
  double bending_factor = 1.0;     ///< k_b in ε + k_b |θi − θj| > ε_crit
  double weak_fraction = 0.1;
  double weak_stiffness_factor = 0.1;
  double restitution = 0.5;
  double friction = 0.0;
  double damping_per_s = 0.0;  ///< mass-proportional damping c (C = c M)
  double contact_stiffness_factor = 1.0;  ///< k_n = factor · E · d_min
  double G_Pa() const { return E_Pa / (2.0 * (1.0 + nu)); }
};

struct Model {
  ParticleStore particles;
  BeamStore beams;
  BeamSection section;
  Material material;
};

/// Particle → beam adjacency in CSR form, in a fixed order (beam index ascending), so gathering
/// per-beam results per particle is race-free and gives the same sums for any thread count.
struct Adjacency {
  std::vector<std::uint32_t> offset;  ///< size n+1
  std::vector<std::uint32_t> beam;    ///< beam index
  std::vector<std::uint8_t> is_i_end;  ///< 1 if the particle is the beam's i end
  void build(std::size_t n_particles, const BeamStore& beams);
};

}  // namespace brisance
