#pragma once
// Random dense packing by sequential ballistic deposition with rolling (Visscher & Bolsterli,
// Nature 239 (1972) 504; the "drop and roll" of Jodrey & Tory). Spheres are dropped one after
// another at uniformly random (x, y) onto a growing bed: each falls vertically until its first
// contact, rolls down over that sphere until it touches a second, rolls in the groove of the two
// until it touches a third, and stops where the three supports hold it (gravity inside the cone
// of the contact normals); a support that pulls instead of pushes is released and rolling
// continues. Motions are circular arcs, so every contact point is found in closed form (no time
// stepping) and placed spheres never overlap. Bulk packing fraction ≈ 0.58.
//
// The bed is laterally periodic (no side walls, so no wall ordering) over the domain's bounding
// box, starts a few diameters below it (the floor-ordered layers are discarded) and grows until
// it covers the top; the domain is then cut out of it, keeping spheres that lie wholly inside.
// Cut surfaces are therefore those of a sample cored from a larger block.
#include <cstdint>

#include "engine/common/stage_monitor.h"
#include "engine/scene/domain.h"
#include "engine/scene/sphere.h"

namespace brisance {

struct DepositionParams {
  double diameter_m = 1e-4;
  double diameter_2_m = 0.0;  ///< 0 = monodisperse
  double fraction_2 = 0.5;    ///< number fraction of diameter_2
  /// Drops computed ahead in parallel per batch; 0 sizes the batch by the bed's area. The
  /// packing does not depend on it (1 is the plain serial deposition).
  std::size_t batch = 0;
};

struct DepositionStats {
  std::size_t deposited = 0;  ///< spheres dropped into the bed (before cutting)
  std::size_t kept = 0;
  std::size_t redone = 0;  ///< drops computed again because an earlier one of their batch was in the way
};

/// Deterministic for a seed, and the same for any thread count: spheres come out in deposition
/// order. Drops are computed in parallel batches (oneTBB) and placed in order (see the .cpp).
/// `monitor` hears stage "packing" with the share of the bed's height filled, and may cancel
/// (Cancelled).
SphereList deposition_packing(const Domain& domain, const DepositionParams& params,
                              std::uint64_t seed, DepositionStats* stats = nullptr,
                              const StageMonitor& monitor = {});

}  // namespace brisance
