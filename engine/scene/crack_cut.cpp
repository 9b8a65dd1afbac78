#include "engine/scene/crack_cut.h"

#include <sstream>

#include "engine/common/error.h"

namespace brisance {

bool CrackGeometry::cuts(Vec3 a, Vec3 b) const {
  // One end strictly above the plane, the other on or below it: a centre lying exactly in the
  // plane counts as below, so every pair is assigned to exactly one side.
  const bool a_up = a.z > plane_z_m, b_up = b.z > plane_z_m;
  if (a_up == b_up) return false;
  const double t = (plane_z_m - a.z) / (b.z - a.z);
  const double x = a.x + t * (b.x - a.x), y = a.y + t * (b.y - a.y);
  return x < depth_m && y >= y_lo_m && y <= y_hi_m;
}

CrackGeometry crack_geometry(const Domain& domain, double depth_fraction, double width_m) {
  const Vec3 size = domain.size_m;
  if (!(width_m > 0 && width_m <= size.y * (1 + 1e-12))) {
    std::ostringstream m;
    m << "scene.crack.width_mm = " << width_m * 1e3
      << " mm does not fit across the cube; allowed 0 < width_mm <= size_y = " << size.y * 1e3
      << " mm";
    throw InputError("/scene/crack/width_mm", m.str());
  }
  if (!(depth_fraction > 0 && depth_fraction < 1)) {
    std::ostringstream m;
    m << "scene.crack.depth_fraction = " << depth_fraction
      << " is out of range; allowed 0 < depth_fraction < 1";
    throw InputError("/scene/crack/depth_fraction", m.str());
  }
  CrackGeometry c;
  c.plane_z_m = 0.5 * size.z;
  c.depth_m = depth_fraction * size.x;
  c.y_lo_m = 0.5 * (size.y - width_m);
  c.y_hi_m = 0.5 * (size.y + width_m);
  return c;
}

CrackCutSummary cut_crack(Model& model, const CrackGeometry& crack) {
  ParticleStore& p = model.particles;
  BeamStore& beams = model.beams;
  CrackCutSummary out;
  for (std::size_t b = 0; b < beams.size(); ++b) {
    const std::uint32_t i = beams.i[b], j = beams.j[b];
    if (!beams.intact[b] || !crack.cuts(p.position(i), p.position(j))) continue;
    beams.intact[b] = 0;
    for (const std::uint32_t k : {i, j}) {
      if (p.region[k] == crack_region::upper_flank || p.region[k] == crack_region::lower_flank)
        continue;
      const bool upper = p.pz[k] > crack.plane_z_m;
      p.region[k] = upper ? crack_region::upper_flank : crack_region::lower_flank;
      p.tag[k] |= tag::free_surface;
      ++(upper ? out.upper_flank : out.lower_flank);
    }
  }
  out.beams_removed = beams.compact();
  return out;
}

}  // namespace brisance
