#pragma once
// The disk scene's packing (Paper I's FEM disks, DESIGN §3.6): one layer of equal spheres in the
// plane z = thickness/2, on a triangular lattice — the (111) plane of the FCC lattice, so the
// disk is the densest one-layer slice of the cylinders' packing, each particle with six
// in-plane neighbours at one diameter. A triangular beam network is elastically isotropic in its
// plane (hexagonal symmetry), which a square layer (FCC's (100) plane) is not.
// Rows run along x; a lattice site sits at the centre (x = y = 0), so the lattice has the hole's
// six-fold symmetry about the axis. Sites whose sphere lies wholly inside the annulus
// hole_radius + r <= ρ <= radius − r are kept.
#include <cstdint>

#include "engine/scene/domain.h"
#include "engine/scene/sphere.h"

namespace brisance {

/// Every triangular-lattice site whose sphere lies inside the disk domain, ordered by row (y),
/// then x.
SphereList disk_packing(const Domain& disk, double diameter_m);

struct DiskEstimate {
  std::uint64_t particles = 0, beams = 0;
};
/// Counts without building: sites per area 2/(√3 d²) over the annulus the centres may occupy;
/// three beams per site (six neighbours, each beam shared), less the missing half at the edges.
DiskEstimate estimate_disk(const Domain& disk, double diameter_m);

}  // namespace brisance
