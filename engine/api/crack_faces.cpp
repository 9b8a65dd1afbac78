#include "engine/api/crack_faces.h"

namespace brisance {

CrackCubeFaces crack_cube_faces(const ParticleStore& p, const CrackGeometry& crack,
                                double face_depth_m) {
  CrackCubeFaces f;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    if (p.region[i] == crack_region::upper_flank) f.flank_a.particles.push_back(i);
    if (p.region[i] == crack_region::lower_flank) f.flank_b.particles.push_back(i);
  }
  f.flank_a.outward_normal = {0, 0, -1};
  f.flank_b.outward_normal = {0, 0, 1};
  f.flank_a.area_m2 = f.flank_b.area_m2 = crack.area_m2();
  f.top = box_face(p, 2, true, face_depth_m);
  f.bottom = box_face(p, 2, false, face_depth_m);
  f.front = box_face(p, 0, true, face_depth_m);
  f.rear = box_face(p, 0, false, face_depth_m);
  return f;
}

}  // namespace brisance
