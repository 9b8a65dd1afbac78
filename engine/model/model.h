#pragma once
// A scene's discrete model: particles, beams, and the constants the kernel needs.
#include <algorithm>
#include <cstddef>
#include <limits>

#include "engine/model/beam_store.h"
#include "engine/model/particle_store.h"

namespace brisance {

struct Material {
  double E_Pa = 19.7e9;
  double nu = 0.2;
  double density_kg_m3 = 2400;
  double strain_threshold = 3e-4;  ///< ε_crit
  double bending_factor = 0.05;    ///< k_b in ε + k_b |θi − θj| > ε_crit (HiDEM: 0.05)
  double weak_fraction = 0.1;
  double weak_stiffness_factor = 0.1;
  double restitution = 0.5;
  double friction = 0.0;
  double damping_per_s = 0.0;  ///< mass-proportional damping c (C = c M)
  double bond_damping_per_s = 0.0;  ///< bond (relative-velocity) damping rate γ (bond_damping.h)
  double contact_stiffness_factor = 1.0;  ///< k_n = factor · E · d_min
  double G_Pa() const { return E_Pa / (2.0 * (1.0 + nu)); }
};

/// The particles whose motion this process computes: [begin, end) of the store. A run on one
/// process owns them all. Under domain decomposition (engine/parallel) a rank owns a range of
/// whole particle blocks of the scene's global order; the other entries are ghost copies of
/// neighbouring ranks' particles, kept current by the halo exchange and never stepped here, and
/// inert padding before them. `begin` is then a multiple of the kernel's block size, so the
/// owned blocks are blocks of the global order and every per-block sum has the same terms.
struct OwnedRange {
  std::size_t begin = 0;
  std::size_t end = std::numeric_limits<std::size_t>::max();  ///< clipped to the store's size
};

struct Model {
  ParticleStore particles;
  BeamStore beams;
  BeamSection section;
  Material material;
  OwnedRange owned;

  std::size_t owned_begin() const { return std::min(owned.begin, particles.size()); }
  std::size_t owned_end() const { return std::min(owned.end, particles.size()); }
  bool owns(std::size_t i) const { return i >= owned.begin && i < owned_end(); }
};

/// Which beams each particle block handles, for a beam pass that stores no per-beam results.
/// A beam is owned by its i end: the block holding i computes it once and adds its loads to i,
/// and to j when j sits in the same block. A beam whose j end lies in another block ("incoming"
/// there) is computed a second time by j's block, for j only. Every particle's sums thus come
/// from one block, in a fixed order, for any thread count (no scatter across threads).
struct Adjacency {
  static constexpr std::size_t kDefaultBlock = 4096;  ///< particles per block
  std::size_t block_particles = kDefaultBlock;
  /// Size n+1: particle q owns entries [first[q], first[q+1]) of the owner order.
  std::vector<std::uint32_t> first;
  /// Beam ids in owner order; empty when the store is already sorted by i (owner order is the
  /// identity, as for every Morton-sorted scene), so sorted scenes pay nothing for it.
  std::vector<std::uint32_t> order;
  std::vector<std::uint32_t> incoming_offset;  ///< size blocks+1, into `incoming`
  std::vector<std::uint32_t> incoming;         ///< per block: beams with j inside, i outside
  /// The same crossing beams seen from their owners: per block (offsets, size blocks+1), its
  /// particles' owned beams whose j lies in another block, in owner order, as their index in
  /// `incoming`. Lets the owner's pass hand each crossing beam's loads to the j end's block.
  std::vector<std::uint32_t> crossing_offset;
  std::vector<std::uint32_t> crossing_slot;

  void build(std::size_t n_particles, const BeamStore& beams,
             std::size_t block_particles = kDefaultBlock);
  std::size_t blocks() const { return incoming_offset.empty() ? 0 : incoming_offset.size() - 1; }
  std::uint32_t owned_beam(std::uint32_t a) const { return order.empty() ? a : order[a]; }
  std::size_t block_of(std::uint32_t particle) const { return particle / block_particles; }
  /// True if an intact beam joins particles a and b.
  bool bonded(const BeamStore& beams, std::uint32_t a, std::uint32_t b) const;
  /// Bytes held (for the benchmarks' bytes per particle and the memory estimate).
  std::size_t bytes() const;
  /// Upper bound of bytes per beam and per particle of a sorted store (each beam incoming and
  /// crossing once).
  static constexpr std::size_t max_bytes_per_beam() { return 2 * sizeof(std::uint32_t); }
  static constexpr std::size_t bytes_per_particle() { return sizeof(std::uint32_t); }
};

}  // namespace brisance
