#pragma once
// Morton (Z-order) sorting of a scene, so particles near in space sit near in memory.
#include <cstdint>
#include <vector>

#include "engine/model/model.h"

namespace brisance {

/// 63-bit Morton key of p within the box [lo, hi] (21 bits per axis).
std::uint64_t morton_key(Vec3 p, Vec3 lo, Vec3 hi);

/// The order (new index k holds old particle order[k]) that sorts particles by Morton key,
/// ties broken by the old index.
std::vector<std::uint32_t> morton_order(const ParticleStore& particles);

/// Sorts particles along the Morton curve and carries the beams along (renumber, then sort by
/// ends). Returns the order applied.
std::vector<std::uint32_t> morton_sort(Model& model);

}  // namespace brisance
