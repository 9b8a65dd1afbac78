#pragma once
// How a scene's particles are split over ranks: each rank owns one contiguous range of whole
// particle blocks of the global (Morton) order, the ranges chosen so that every rank holds about
// the same number of particles. Consecutive blocks of a space-filling curve are compact in space,
// so each range is a compact subdomain, whatever the shape of the scene (a cylinder with a hole
// balances like a box); a rank boundary is a block boundary, where the owner-block beam pass
// already computes a block-crossing beam on each side.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

namespace brisance::parallel {

struct Partition {
  /// Rank r owns global particles [first[r], first[r+1]); size ranks+1.
  std::vector<std::uint64_t> first;
  std::size_t block_particles = 0;

  int ranks() const { return static_cast<int>(first.size()) - 1; }
  std::uint64_t begin(int r) const { return first[r]; }
  std::uint64_t end(int r) const { return first[r + 1]; }
  std::uint64_t count(int r) const { return first[r + 1] - first[r]; }
  /// The rank owning global particle g.
  int owner(std::uint64_t g) const;
  /// Largest rank's particle count over the mean (1 = perfect balance).
  double imbalance() const;
};

/// Splits n particles (blocks of `block_particles`) over `ranks`. Throws InputError when there
/// are fewer blocks than ranks (a rank would own nothing).
Partition partition_blocks(std::uint64_t n_particles, int ranks, std::size_t block_particles);

/// Per-rank load of a decomposed run, for the result's provenance.ranks and the docs: particles,
/// beams, ghosts and contact candidates per rank and their imbalance (max / mean).
struct RankLoad {
  std::uint64_t particles = 0, beams = 0, ghosts = 0;
};
nlohmann::json rank_load_json(const std::vector<RankLoad>& per_rank);

}  // namespace brisance::parallel
