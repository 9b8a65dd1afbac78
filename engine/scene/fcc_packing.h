#pragma once
// Face-centred cubic lattice filling a domain: nearest-neighbour distance = the particle
// diameter (touching spheres), cubic axes along x, y, z, packing fraction π/(3√2) ≈ 0.7405.
// Box: a lattice site at (r, r, r), so a box of edge n·a + d (a = d√2) holds n×n×n whole cells.
// Cylinder: a lattice site on the axis at z = r.
#include "engine/scene/domain.h"
#include "engine/scene/sphere.h"

namespace brisance {

/// Every lattice site whose sphere lies inside `domain`, ordered z, then y, then x.
SphereList fcc_packing(const Domain& domain, double diameter_m);

}  // namespace brisance
