#pragma once
// The pre-cut edge crack of the crack cube (seed Paper IV Fig. 4a, DESIGN §3.6).
//
// The cube spans [0, size] on each axis. The crack lies in the mid-plane z = size_z / 2, opens
// at the mouth face x = 0 and runs in +x to the tip at x = depth; across its front it spans
// y in [y_lo, y_hi], centred on the face ("width", Paper IV Fig. 4b: 1.5 mm × 1 mm in a 3 mm
// cube). No particle is removed: the crack is the set of beams whose chord crosses the plane
// inside that rectangle, so the flanks start in contact with zero opening and the crack
// surfaces keep the roughness of the packing.
#include <cstddef>
#include <cstdint>

#include "engine/model/model.h"
#include "engine/scene/domain.h"

namespace brisance {

struct CrackGeometry {
  double plane_z_m = 0;       ///< the crack plane z = plane_z
  double depth_m = 0;         ///< the tip line x = depth (the mouth is x = 0)
  double y_lo_m = 0, y_hi_m = 0;
  double area_m2() const { return depth_m * (y_hi_m - y_lo_m); }
  /// True when the segment a–b crosses the crack plane at a point inside the crack rectangle.
  bool cuts(Vec3 a, Vec3 b) const;
};

/// The crack of a box `domain`: depth = depth_fraction × size_x, width centred on y.
/// Throws InputError ("/scene/crack/width_mm") when the width exceeds size_y.
CrackGeometry crack_geometry(const Domain& domain, double depth_fraction, double width_m);

/// ParticleStore::region ids of the crack cube: the particles that lost a beam to the cut, on
/// the side z > plane (upper flank) or z <= plane (lower flank).
namespace crack_region {
inline constexpr std::uint16_t upper_flank = 1;
inline constexpr std::uint16_t lower_flank = 2;
}  // namespace crack_region

struct CrackCutSummary {
  std::size_t beams_removed = 0;
  std::size_t upper_flank = 0, lower_flank = 0;  ///< particles per flank
};

/// Removes every beam the crack cuts (BeamStore order of the rest kept), sets region to the
/// flank id of each particle that lost such a beam, and tags those particles free_surface: they
/// face a gap and must take part in the contact search when the flanks close again.
CrackCutSummary cut_crack(Model& model, const CrackGeometry& crack);

}  // namespace brisance
