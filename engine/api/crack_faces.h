#pragma once
// The loaded faces of a crack cube (DESIGN §3.6, Paper IV Fig. 4a) from a built scene: the two
// crack flanks the cut marked (engine/scene/crack_cut.h) and the cube's four loaded faces.
#include "engine/loads/crack_pressure.h"
#include "engine/scene/crack_cut.h"

namespace brisance {

/// Flanks: the particles whose region is a flank id, each flank with the crack's area
/// (depth × width) and its normal into the gap (upper flank −z, lower flank +z). Top/bottom
/// (z), front (x = size_x, ahead of the tip) and rear (x = 0, the mouth): the particles whose
/// sphere comes within `face_depth_m` of that face of the packing's bounding box.
CrackCubeFaces crack_cube_faces(const ParticleStore& p, const CrackGeometry& crack,
                                double face_depth_m);

}  // namespace brisance
